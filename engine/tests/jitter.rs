//! A jittered lattice block: every particle within its bound of its site, the same offsets on
//! every run, and a real displacement (not a lattice).

mod common;

use common::uniform_gas;
use sph_engine::Boundary;

#[test]
fn jitter_is_bounded_reproducible_and_real() {
    let lattice = uniform_gas(2, 20, Boundary::Periodic);
    let mut jittered = lattice.clone();
    jittered.blocks[0].jitter = Some(0.2);
    let sites = lattice.particles::<2>().unwrap().x;
    let a = jittered.particles::<2>().unwrap().x;
    let b = jittered.particles::<2>().unwrap().x;
    assert_eq!(a, b, "the offsets come from a fixed seed");
    let spacing = lattice.blocks[0].spacing;
    let mut largest: f64 = 0.0;
    for (x, s) in a.iter().zip(&sites) {
        for k in 0..2 {
            let d = (x[k] - s[k]).abs();
            assert!(d <= 0.1 * spacing, "offset {d} beyond a/2 = 0.1 spacing");
            largest = largest.max(d);
        }
    }
    // 800 uniform draws on [0, 0.1·spacing]: the largest is within 1 % of the bound.
    assert!(largest > 0.099 * spacing, "{largest}");
}
