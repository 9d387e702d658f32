//! `CellGrid::for_each_within_below`, the search the wall particles use for their fluid
//! neighbours, finds exactly what `for_each_within` finds below the limit, in the same order
//! (the sums over it, and so the runs, stay bit-identical).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_engine::neighbours::CellGrid;
use sph_engine::Vector;

fn check<const D: usize>(periodic: [bool; D]) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let x: Vec<Vector<D>> = (0..600)
        .map(|_| Vector::<D>::from_fn(|_, _| rng.gen::<f64>()))
        .collect();
    let (lo, hi) = (Vector::<D>::zeros(), Vector::<D>::repeat(1.0));
    let grid = CellGrid::build(&x, lo, hi, periodic, 0.08);
    for limit in [0, 1, 250, 599, 600] {
        for a in (0..x.len()).step_by(17) {
            for radius in [0.05, 0.08, 0.2] {
                let mut all = Vec::new();
                grid.for_each_within(&x, &x[a], radius, |j, r, r2| {
                    if j < limit {
                        all.push((j, r, r2));
                    }
                });
                let mut below = Vec::new();
                grid.for_each_within_below(&x, &x[a], radius, limit, |j, r, r2| {
                    below.push((j, r, r2))
                });
                assert_eq!(
                    all, below,
                    "D = {D}, a = {a}, limit = {limit}, radius {radius}"
                );
            }
        }
    }
}

#[test]
fn finds_the_particles_below_the_limit_in_the_same_order() {
    check::<1>([false]);
    check::<2>([false, true]);
    check::<3>([false, false, true]);
}
