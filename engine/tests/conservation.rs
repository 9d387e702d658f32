//! Conservation laws: momentum to round-off in a periodic box, energy of an adiabatic flow, and
//! a gas at rest next to a wall staying at rest.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_engine::*;

/// Random velocities (uniform in [−0.5, 0.5] per component, a Mach ~0.4 flow) on a uniform gas.
fn random_velocity_sim<const D: usize>(n: usize, seed: u64) -> Simulation<D> {
    let scene = common::uniform_gas(D, n, Boundary::Periodic);
    let mut init = scene.particles::<D>().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for v in &mut init.v {
        for k in 0..D {
            v[k] = rng.gen_range(-0.5..0.5);
        }
    }
    Simulation::new(scene.config::<D>().unwrap(), init).unwrap()
}

fn momentum_is_conserved<const D: usize>(n: usize) {
    let mut sim = random_velocity_sim::<D>(n, 7);
    let d0 = sim.diagnostics();
    // Scale for "relative": the sum of |m v|, which the momentum sum is a cancellation of.
    let p = sim.particles();
    let scale: f64 = (0..p.n_real).map(|i| p.m[i] * p.v[i].norm()).sum();
    let mut worst: f64 = 0.0;
    for _ in 0..60 {
        let d = sim.step().unwrap();
        for k in 0..3 {
            worst = worst.max((d.momentum[k] - d0.momentum[k]).abs() / scale);
        }
    }
    assert!(worst < 1e-12, "{D}D: relative momentum change {worst:e}");
}

#[test]
fn momentum_is_conserved_to_round_off_in_a_periodic_box() {
    momentum_is_conserved::<1>(200);
    momentum_is_conserved::<2>(24);
    momentum_is_conserved::<3>(10);
}

#[test]
fn energy_error_of_a_periodic_random_flow_is_second_order_in_dt() {
    // The pair terms conserve energy exactly; what is left is the integrator's O(Δt²) error, so
    // halving the Courant number must cut the drift by about 4 (we ask for 3).
    let drift = |cfl: f64| {
        let scene = common::uniform_gas(2, 24, Boundary::Periodic);
        let mut init = scene.particles::<2>().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for v in &mut init.v {
            v[0] = rng.gen_range(-0.5..0.5);
            v[1] = rng.gen_range(-0.5..0.5);
        }
        let mut cfg = scene.config::<2>().unwrap();
        cfg.numerics.time.cfl = cfl;
        cfg.numerics.time.end = 0.02;
        let mut sim = Simulation::new(cfg, init).unwrap();
        let e0 = sim.diagnostics().total_energy;
        while !sim.finished() {
            sim.step().unwrap();
        }
        ((sim.diagnostics().total_energy - e0) / e0).abs()
    };
    let (coarse, fine) = (drift(0.3), drift(0.15));
    assert!(coarse < 1e-3, "drift {coarse:e}");
    assert!(
        coarse / fine > 3.0,
        "drift {coarse:e} at C = 0.3, {fine:e} at C = 0.15"
    );
}

#[test]
fn a_gas_at_rest_next_to_walls_stays_at_rest() {
    for d in 1..=3 {
        let n = [0, 100, 20, 8][d];
        let mut scene = common::uniform_gas(d, n, Boundary::Wall);
        scene.numerics.time.end = 0.1;
        let sim = common::run(&scene);
        let f = sim.frame();
        let vmax =
            f.v.iter()
                .map(|v| v.iter().map(|c| c.abs()).fold(0.0, f64::max))
                .fold(0.0, f64::max);
        // Sound speed is 1.18: any wall disturbance would show at O(0.01) by t = 0.1.
        assert!(
            vmax < 1e-10,
            "{d}D: a gas at rest moved, max |v| = {vmax:e}"
        );
        // The summed density of a lattice differs from the nominal 1 by the kernel's
        // discretisation error (~1e-3), but near the walls it must equal the interior value.
        let (lo, hi) = f
            .rho
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &r| (l.min(r), h.max(r)));
        assert!(
            hi - lo < 1e-10,
            "{d}D: density near the walls differs by {:e}",
            hi - lo
        );
    }
}
