//! Whole-step throughput of the engine: particle-steps/s and neighbour interactions/s for a
//! uniform ideal gas with random velocities (so viscosity and conductivity are active) in a
//! periodic box, in 1D, 2D and 3D.
//!
//! `cargo bench -p sph-engine --bench throughput [-- --quick]` (quick: skip the 1e6 3D case).

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_engine::physics::{Eos, IdealGas, Monaghan1997, Price2008, Viscosity, WallSlip};
use sph_engine::scene::{BlockKind, LatticeBlock};
use sph_engine::*;

fn scene(d: usize, per_axis: usize) -> Scene {
    let s = 1.0 / per_axis as f64;
    Scene {
        dimension: d,
        domain_min: vec![0.0; d],
        domain_max: vec![1.0; d],
        boundaries: vec![Boundary::Periodic; d],
        blocks: vec![LatticeBlock {
            min: vec![0.0; d],
            counts: vec![per_axis; d],
            spacing: s,
            density: 1.0,
            thermo: InitialThermo::Pressure(1.0),
            velocity: vec![0.0; d],
            kind: BlockKind::Fluid,
            hydrostatic: false,
        }],
        kernel: Kernel::CubicSpline,
        eta: 1.2,
        smoothing: SmoothingLength::Adaptive { tolerance: 1e-6 },
        density: DensityMethod::Summation { shepard: false },
        integrator: Integrator::VerletDkd,
        time: TimeControl {
            end: 1.0,
            cfl: 0.3,
            acceleration_factor: 0.25,
            fixed_dt: None,
            dt_min: 1e-12,
            max_steps: u64::MAX,
        },
        eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
        viscosity: Some(Viscosity::Monaghan1997(Monaghan1997 {
            alpha: 1.0,
            beta: 2.0,
        })),
        conductivity: Some(Price2008 { alpha_u: 1.0 }),
        gravity: None,
        physical_viscosity: None,
        delta_sph: None,
        wall_slip: WallSlip::NoSlip,
        xsph: None,
        shepard_every: None,
    }
}

fn bench<const D: usize>(per_axis: usize, steps: u64) {
    let sc = scene(D, per_axis);
    let mut init = sc.particles::<D>().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for v in &mut init.v {
        for k in 0..D {
            v[k] = rng.gen_range(-0.1..0.1);
        }
    }
    let n = init.x.len();
    let t0 = Instant::now();
    let mut sim = Simulation::new(sc.config::<D>().unwrap(), init).unwrap();
    let setup = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut pairs = 0.0;
    for _ in 0..steps {
        let d = sim.step().unwrap();
        pairs += d.mean_neighbours * n as f64;
    }
    let wall = t1.elapsed().as_secs_f64();
    let bytes = sim.particles().bytes() as f64 / n as f64;
    println!(
        "{D}D  N = {n:>8}  steps {steps:>3}  {:>8.3} s/step  {:>10.3e} particle-steps/s  {:>10.3e} interactions/s  {:>6.1} neighbours  {bytes:>5.0} B/particle (arrays)  setup {setup:.2} s",
        wall / steps as f64,
        n as f64 * steps as f64 / wall,
        pairs / wall,
        pairs / (n as f64 * steps as f64),
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    println!("threads: {}", rayon::current_num_threads());
    bench::<1>(10_000, 50);
    bench::<1>(100_000, 10);
    bench::<2>(100, 20);
    bench::<2>(316, 5);
    bench::<3>(22, 10);
    bench::<3>(46, 3);
    if !quick {
        bench::<3>(100, 2);
    }
}
