//! Bit-identical results for any rayon thread count.

mod common;

use sph_engine::*;

fn run_with_threads(scene: &Scene, threads: usize) -> Frame<'static> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| common::run(scene).frame().into_owned())
}

#[test]
fn results_are_bit_identical_with_one_and_two_threads() {
    for d in [1usize, 2, 3] {
        let n = [0, 300, 24, 9][d];
        let mut scene = common::uniform_gas(d, n, Boundary::Wall);
        // A pressure jump so that something happens.
        let mut hot = scene.blocks[0].clone();
        scene.blocks[0].counts[0] = n / 2;
        hot.min[0] = 0.5;
        hot.counts[0] = n - n / 2;
        hot.thermo = InitialThermo::Pressure(3.0);
        scene.blocks.push(hot);
        scene.numerics.time.end = 0.15;
        let a = run_with_threads(&scene, 1);
        let b = run_with_threads(&scene, 2);
        assert!(a.step > 5);
        assert_eq!(a, b, "{d}D differs between 1 and 2 threads");
        // The pairs' arithmetic in f32 is as deterministic: one h, the plain loop in f32x4.
        scene.numerics.smoothing = SmoothingLength::Fixed;
        scene.terms.conductivity = None;
        scene.numerics.precision = Precision::Mixed;
        let a = run_with_threads(&scene, 1);
        let b = run_with_threads(&scene, 2);
        assert!(a.step > 5);
        assert_eq!(
            a, b,
            "{d}D in mixed precision differs between 1 and 2 threads"
        );
    }
}
