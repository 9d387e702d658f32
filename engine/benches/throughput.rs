//! Whole-step throughput of the engine: particle-steps/s and neighbour interactions/s for a
//! uniform ideal gas with random velocities (so viscosity and conductivity are active) in a
//! periodic box, in 1D, 2D and 3D.
//!
//! `cargo bench -p sph-engine --bench throughput [-- --quick]` (quick: skip the 1e6 3D case).

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_engine::*;

#[path = "../tests/common/mod.rs"]
mod common;

/// The tests' uniform gas in a periodic box, with the production h tolerance and no end.
fn scene(d: usize, per_axis: usize) -> Scene {
    let mut s = common::uniform_gas(d, per_axis, Boundary::Periodic);
    s.numerics.smoothing = SmoothingLength::Adaptive { tolerance: 1e-6 };
    s.numerics.time.end = 1.0;
    s.numerics.time.max_steps = u64::MAX;
    s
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
