//! The Morris & Monaghan 1997 switch on a shock tube: α decays to its floor where nothing is
//! compressed and stays high at the shock.

mod common;

use sph_engine::physics::{MorrisMonaghan1997, Price2008Switch};
use sph_engine::scene::LatticeBlock;
use sph_engine::*;

#[test]
fn alpha_is_high_at_the_shock_and_at_the_floor_elsewhere() {
    // Sod's states on [0, 1], diaphragm at 0.5, 200 + 25 equal-mass particles, t = 0.1.
    let mut scene = common::uniform_gas(1, 200, Boundary::Wall);
    let left = scene.blocks[0].clone();
    scene.blocks = vec![
        LatticeBlock {
            counts: vec![200],
            spacing: 0.0025,
            ..left.clone()
        },
        LatticeBlock {
            min: vec![0.5],
            counts: vec![25],
            spacing: 0.02,
            density: 0.125,
            thermo: InitialThermo::Pressure(0.1),
            ..left
        },
    ];
    scene.numerics.time.end = 0.1;
    let switch = MorrisMonaghan1997 {
        alpha_min: 0.1,
        alpha_max: 1.0,
        decay: 0.1,
    };
    scene.terms.viscosity_switch = Some(switch);
    scene.terms.conductivity_switch = Some(Price2008Switch {
        alpha_min: 0.0,
        alpha_max: 1.0,
        decay: 0.1,
    });
    let sim = common::run(&scene);
    let AnySimulation::D1(sim) = sim else {
        unreachable!("a 1D scene")
    };
    let p = sim.particles();
    let n = p.n_real;
    let state = p
        .states
        .viscosity_switch
        .as_ref()
        .expect("the switch's state");
    let alpha = &state.alpha;
    assert_eq!(alpha.len(), p.len(), "fluid, walls and ghosts carry α");
    assert_eq!(state.dalpha.len(), n);
    assert!(alpha[..n]
        .iter()
        .all(|&a| (switch.alpha_min..=switch.alpha_max).contains(&a)));
    // Left of the rarefaction head (0.5 − c_L t = 0.38) the gas is at rest: α started at 1 and
    // decays exactly as α_min + 0.9 e^(−t/τ), τ = h/(σ c) = 1.2 · 0.0025 / (0.1 · sqrt(1.4)).
    let quiet = (0..n)
        .filter(|&i| p.x[i][0] < 0.3)
        .map(|i| alpha[i])
        .fold(0.0, f64::max);
    // At the shock (exact position 0.5 + 1.752 t = 0.675) the compression keeps α high.
    let at_shock = (0..n)
        .filter(|&i| (p.x[i][0] - 0.675).abs() < 0.03)
        .map(|i| alpha[i])
        .fold(0.0, f64::max);
    println!("largest α: {quiet:.4} left of x = 0.3, {at_shock:.3} at the shock");
    assert!(
        quiet < switch.alpha_min + 0.02,
        "α left of the rarefaction {quiet}"
    );
    assert!(at_shock > 0.5, "α at the shock {at_shock}");
    // The conductivity switch's α_u likewise; the states of the terms that are off are absent.
    let alpha_u = &p
        .states
        .conductivity_switch
        .as_ref()
        .expect("its state")
        .alpha;
    assert_eq!(alpha_u.len(), p.len());
    let s = &p.states;
    assert!(s.xsph.is_none() && s.transport.is_none() && s.edac.is_none());
}
