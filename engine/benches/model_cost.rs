//! "A case pays only for what it enables", measured: the same 1D gas with gravity absent and
//! with g = 0 (the term then runs but adds nothing), and the bytes per particle of the particle
//! arrays for a 1D gas against a 3D liquid.
//!
//! `cargo bench -p sph-engine --bench model_cost`

use std::time::Instant;

use sph_engine::physics::{Eos, Gravity, Monaghan1992, Tait, Terms, Viscosity, WallSlip};
use sph_engine::scene::{BlockKind, LatticeBlock};
use sph_engine::*;

#[path = "../tests/common/mod.rs"]
mod common;

/// The tests' uniform gas, on the quintic spline with a drift so the flow is not static.
fn gas_1d(n: usize, gravity: Option<Gravity>) -> Scene {
    let mut s = common::uniform_gas(1, n, Boundary::Periodic);
    s.blocks[0].velocity = vec![0.1];
    s.numerics.kernel = Kernel::QuinticSpline;
    s.numerics.eta = 1.0;
    s.numerics.smoothing = SmoothingLength::Adaptive { tolerance: 1e-6 };
    s.numerics.time.end = 1.0;
    s.numerics.time.max_steps = u64::MAX;
    s.terms.gravity = gravity;
    s
}

fn liquid_3d(n: usize) -> Scene {
    let s = 1.0 / n as f64;
    Scene {
        dimension: 3,
        domain_min: vec![0.0; 3],
        domain_max: vec![1.0, 1.0, 1.5],
        boundaries: vec![Boundary::Solid; 3],
        blocks: vec![LatticeBlock {
            min: vec![0.0; 3],
            counts: vec![n; 3],
            spacing: s,
            density: 1000.0,
            thermo: InitialThermo::Density,
            velocity: vec![0.0; 3],
            kind: BlockKind::Fluid,
            hydrostatic: true,
            energy_injection: None,
            radial_velocity: None,
            velocity_field: None,
            jitter: None,
            motion: None,
            region: None,
            layers: None,
        }],
        numerics: Numerics {
            kernel: Kernel::CubicSpline,
            eta: 1.3,
            smoothing: SmoothingLength::Fixed,
            density: DensityMethod::Continuity,
            integrator: Integrator::VerletDkd,
            time: TimeControl {
                end: 1.0,
                cfl: 0.3,
                acceleration_factor: 0.25,
                fixed_dt: None,
                dt_min: 1e-12,
                max_steps: u64::MAX,
            },
            shepard_every: None,
            precision: Default::default(),
        },
        terms: Terms {
            eos: Eos::Tait(Tait {
                rho0: 1000.0,
                c0: 44.3,
                gamma: 7.0,
                background_pressure: 0.0,
            }),
            viscosity: Some(Viscosity::Monaghan1992(Monaghan1992 {
                alpha: 0.1,
                beta: 0.0,
                epsilon: 0.01,
            })),
            viscosity_switch: None,
            conductivity: None,
            conductivity_switch: None,
            gravity: Some(Gravity([0.0, 0.0, -9.81])),
            physical_viscosity: None,
            delta_sph: None,
            wall_slip: WallSlip::NoSlip,
            xsph: None,
            transport: None,
            edac: None,
        },
    }
}

fn time_steps(scene: &Scene, steps: usize) -> f64 {
    let mut sim = AnySimulation::new(scene).unwrap();
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    t0.elapsed().as_secs_f64() / steps as f64
}

fn main() {
    println!("threads: {}", rayon::current_num_threads());
    let n = 100_000;
    // Alternate the two, three rounds each, and take the best of each to damp machine noise.
    let (mut absent, mut zero) = (f64::MAX, f64::MAX);
    for _ in 0..3 {
        absent = absent.min(time_steps(&gas_1d(n, None), 20));
        zero = zero.min(time_steps(&gas_1d(n, Some(Gravity([0.0; 3]))), 20));
    }
    println!(
        "1D gas, N = {n}: gravity absent {:.3} ms/step, gravity g = 0 {:.3} ms/step ({:+.1} %)",
        absent * 1e3,
        zero * 1e3,
        (zero / absent - 1.0) * 100.0
    );
    let per_particle = |s: &Scene| match AnySimulation::new(s).unwrap() {
        AnySimulation::D1(sim) => sim.particles().bytes() as f64 / sim.particles().len() as f64,
        AnySimulation::D2(sim) => sim.particles().bytes() as f64 / sim.particles().len() as f64,
        AnySimulation::D3(sim) => sim.particles().bytes() as f64 / sim.particles().len() as f64,
    };
    println!("particle arrays: 1D gas {:.0} B/particle; 3D liquid with walls {:.0} B/particle (fluid + wall + ghosts)", per_particle(&gas_1d(n, None)), per_particle(&liquid_3d(20)));
}
