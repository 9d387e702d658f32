//! Neighbour search cost (divan): building the cell grid (counting sort) and visiting every
//! pair within the support, for a jittered lattice of N particles in 2D and 3D with the
//! production cell size (ζ h, h = 1.3 Δx, Wendland support ζ = 2).
//!
//! `cargo bench -p sph-engine --bench neighbour_search`

use divan::black_box;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use sph_engine::neighbours::CellGrid;
use sph_engine::Vector;

fn main() {
    divan::main();
}

const SIZES: [usize; 3] = [4_000, 100_000, 1_000_000];

/// A lattice of about `n` particles of spacing 1 in a cube, each moved by up to 0.1 spacing.
fn lattice<const D: usize>(n: usize) -> (Vec<Vector<D>>, f64) {
    let per_axis = (n as f64).powf(1.0 / D as f64).round() as usize;
    let total = per_axis.pow(D as u32);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let x = (0..total)
        .map(|i| {
            let mut p = Vector::<D>::zeros();
            let mut rest = i;
            for k in 0..D {
                p[k] = (rest % per_axis) as f64 + 0.5 + rng.gen_range(-0.1..0.1);
                rest /= per_axis;
            }
            p
        })
        .collect();
    (x, per_axis as f64)
}

const H: f64 = 1.3;
const ZETA: f64 = 2.0;

fn grid<const D: usize>(x: &[Vector<D>], width: f64, h: &[f64]) -> CellGrid<D> {
    CellGrid::build_with_h(
        x,
        Some(h),
        Vector::zeros(),
        Vector::repeat(width),
        [false; D],
        ZETA * H,
    )
}

#[divan::bench(consts = [2, 3], args = SIZES, sample_count = 10)]
fn build<const D: usize>(bencher: divan::Bencher, n: usize) {
    let (x, width) = lattice::<D>(n);
    let h = vec![H; x.len()];
    bencher
        .counter(divan::counter::ItemsCount::new(x.len()))
        .bench(|| grid(black_box(&x), width, &h));
}

/// Every pair within ζh of every particle, summing 1/r² as a stand-in for the physics.
#[divan::bench(consts = [2, 3], args = SIZES, sample_count = 10)]
fn pairs<const D: usize>(bencher: divan::Bencher, n: usize) {
    let (x, width) = lattice::<D>(n);
    let h = vec![H; x.len()];
    let g = grid(&x, width, &h);
    bencher
        .counter(divan::counter::ItemsCount::new(x.len()))
        .bench(|| {
            (0..x.len())
                .into_par_iter()
                .map_init(Vec::new, |buf, a| {
                    let mut s = 0.0;
                    g.for_each_pair_buffered(&x, &x[a], H, ZETA, buf, |_, _, r2| {
                        if r2 > 0.0 {
                            s += 1.0 / r2;
                        }
                    });
                    s
                })
                .sum::<f64>()
        });
}

/// The same sum through the unbuffered search, for comparison.
#[divan::bench(consts = [2, 3], args = SIZES, sample_count = 10)]
fn pairs_unbuffered<const D: usize>(bencher: divan::Bencher, n: usize) {
    let (x, width) = lattice::<D>(n);
    let h = vec![H; x.len()];
    let g = grid(&x, width, &h);
    bencher
        .counter(divan::counter::ItemsCount::new(x.len()))
        .bench(|| {
            (0..x.len())
                .into_par_iter()
                .map(|a| {
                    let mut s = 0.0;
                    g.for_each_pair(&x, &x[a], H, ZETA, |_, _, r2| {
                        if r2 > 0.0 {
                            s += 1.0 / r2;
                        }
                    });
                    s
                })
                .sum::<f64>()
        });
}
