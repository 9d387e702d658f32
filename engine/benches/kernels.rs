//! Kernel evaluation cost (divan): W, ∂W/∂r and the fused W/∂W/∂r/∂W/∂h of every kernel, over
//! a sweep of separations covering the support, in 2D and 3D.
//!
//! `cargo bench -p sph-engine --bench kernels`

use divan::black_box;
use sph_engine::Kernel;

fn main() {
    divan::main();
}

/// Separations spread over [0, ζh) so both branches of the piecewise kernels are taken.
fn separations(k: Kernel, h: f64) -> Vec<f64> {
    (0..1024)
        .map(|i| (i as f64 + 0.5) / 1024.0 * k.support() * h)
        .collect()
}

const KERNELS: [Kernel; 4] = Kernel::ALL;

#[divan::bench(args = KERNELS, consts = [2, 3])]
fn w<const D: usize>(bencher: divan::Bencher, k: Kernel) {
    let r = separations(k, 1.3);
    bencher
        .counter(divan::counter::ItemsCount::new(r.len()))
        .bench(|| r.iter().map(|&r| k.w(black_box(r), 1.3, D)).sum::<f64>());
}

#[divan::bench(args = KERNELS, consts = [2, 3])]
fn dw_dr<const D: usize>(bencher: divan::Bencher, k: Kernel) {
    let r = separations(k, 1.3);
    bencher
        .counter(divan::counter::ItemsCount::new(r.len()))
        .bench(|| {
            r.iter()
                .map(|&r| k.dw_dr(black_box(r), 1.3, D))
                .sum::<f64>()
        });
}

#[divan::bench(args = KERNELS, consts = [2, 3])]
fn eval<const D: usize>(bencher: divan::Bencher, k: Kernel) {
    let r = separations(k, 1.3);
    bencher
        .counter(divan::counter::ItemsCount::new(r.len()))
        .bench(|| {
            r.iter()
                .map(|&r| {
                    let v = k.eval(black_box(r), 1.3, D);
                    v.w + v.dw_dr + v.dw_dh
                })
                .sum::<f64>()
        });
}
