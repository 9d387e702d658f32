//! Scenes shared by the engine's integration tests.
#![allow(dead_code)]

use sph_engine::physics::*;
use sph_engine::scene::{BlockKind, LatticeBlock};
use sph_engine::*;

/// A uniform ideal gas (ρ = 1, P = 1) filling the unit box of dimension `d` with `n` particles
/// per axis.
pub fn uniform_gas(d: usize, n: usize, boundary: Boundary) -> Scene {
    let s = 1.0 / n as f64;
    Scene {
        dimension: d,
        domain_min: vec![0.0; d],
        domain_max: vec![1.0; d],
        boundaries: vec![boundary; d],
        blocks: vec![LatticeBlock {
            min: vec![0.0; d],
            counts: vec![n; d],
            spacing: s,
            density: 1.0,
            thermo: InitialThermo::Pressure(1.0),
            velocity: vec![0.0; d],
            kind: BlockKind::Fluid,
            hydrostatic: false,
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
            eta: 1.2,
            smoothing: SmoothingLength::Adaptive { tolerance: 1e-8 },
            density: DensityMethod::Summation { shepard: false },
            integrator: Integrator::VerletDkd,
            time: TimeControl {
                end: 0.05,
                cfl: 0.3,
                acceleration_factor: 0.25,
                fixed_dt: None,
                dt_min: 1e-12,
                max_steps: 100_000,
            },
            shepard_every: None,
            precision: Default::default(),
        },
        terms: Terms {
            eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
            viscosity: Some(Viscosity::Monaghan1997(Monaghan1997 {
                alpha: 1.0,
                beta: 2.0,
            })),
            viscosity_switch: None,
            conductivity: Some(Price2008 { alpha_u: 1.0 }),
            conductivity_switch: None,
            gravity: None,
            physical_viscosity: None,
            delta_sph: None,
            wall_slip: WallSlip::NoSlip,
            xsph: None,
            transport: None,
            edac: None,
        },
    }
}

/// Runs to the end, returning the final state.
pub fn run(scene: &Scene) -> AnySimulation {
    let mut sim = AnySimulation::new(scene).expect("scene starts");
    while !sim.finished() {
        sim.step().expect("step");
    }
    sim
}
