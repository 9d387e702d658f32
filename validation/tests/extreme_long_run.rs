//! A long run (issue #6): 1e5 steps of an adiabatic, inviscid periodic gas, with its energy
//! drift reported and bounded.
//!
//! `cases/extreme/long_run_1d.json`: 64 particles on a periodic unit interval, a 1 % pressure
//! perturbation in eight steps (sound waves that cross the box ~120 times), no artificial
//! viscosity or conductivity, a fixed step of 0.001 (Courant number ≈ 0.075). Inviscid SPH is
//! Hamiltonian, so the energy error of the second-order integrator stays O(Δt²) instead of
//! drifting.

use sph_runner::{self as runner, Quiet};

#[test]
fn hundred_thousand_inviscid_steps_conserve_energy() {
    let path = format!(
        "{}/../cases/extreme/long_run_1d.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let case = sph_proto::parse_case(&std::fs::read_to_string(path).unwrap(), &Default::default())
        .unwrap();
    let s = runner::run(&case, &mut Quiet).unwrap();
    let drift = s.energy_drift();
    println!(
        "long_run_1d: {} particles, {} steps, energy drift {drift:+.3e}, momentum change {:.1e}",
        s.particles,
        s.steps,
        s.momentum_change()
    );
    assert_eq!(s.steps, 100_000);
    // The acoustic energy is ~1e-5 of the total; a drift of 1e-6 is a tenth of it, far above
    // the measured figure and far below what a growing mode produces (which the engine stops at
    // 1e-2 as Unstable).
    assert!(drift.abs() < 1e-6, "energy drift {drift}");
    // Pair forces are antisymmetric: the momentum of a periodic box stays at round-off.
    assert!(s.momentum_change() < 1e-12, "{}", s.momentum_change());
}
