//! Summation density with the smoothing length from the density (Price 2012, §2.7; docs/numerics.md
//! "Density and smoothing length"):
//!
//! `ρ_a = Σ_b m_b W_ab(h_a)` (the sum includes `b = a`), `h_a = η (m_a/ρ_a)^{1/d}`,
//! solved together per particle by Newton–Raphson on `f(h) = Σ_b m_b W_ab(h) − m_a (η/h)^d`,
//! `f'(h) = Σ_b m_b ∂W_ab/∂h + d m_a (η/h)^d / h`, and the grad-h term
//! `Ω_a = 1 − (∂h_a/∂ρ_a) Σ_b m_b ∂W_ab/∂h_a = 1 + h_a/(d ρ_a) Σ_b m_b ∂W_ab/∂h_a`.
//!
//! Optional Shepard normalisation: `ρ̃_a = ρ_a / Σ_b (m_b/ρ_b) W_ab(h_a)`.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::cancel::Cancel;
use crate::error::EngineError;
use crate::kernel::Kernel;
use crate::neighbours::{Candidate, CellGrid};
use crate::particles::Particles;

const MAX_ITERATIONS: usize = 60;

/// Particles between two polls of the cancellation hook in a density pass.
const CANCEL_POLL: usize = 64;

/// `x` limited to `[lo, hi]`, the same comparisons as `f64::clamp`, which panics when a bound
/// is NaN (an h gone non-finite through an underflowed mass); here a NaN bound leaves `x` as
/// it is and the iteration goes on to converge or to fail with a named error.
#[inline]
fn within(x: f64, lo: f64, hi: f64) -> f64 {
    let mut x = x;
    if x < lo {
        x = lo;
    }
    if x > hi {
        x = hi;
    }
    x
}

/// The outcome of a density pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DensityPass {
    Done,
    /// Some particle needs a smoothing length above the grid's cap: rebuild with this h.
    NeedsWiderGrid {
        h: f64,
    },
}

struct Solved {
    rho: f64,
    h: f64,
    omega: f64,
    wants: Option<f64>,
}

/// Sums `(Σ m W, Σ m ∂W/∂h)` at smoothing length `h` around particle `a`.
fn sums<const D: usize>(
    p: &Particles<D>,
    grid: &CellGrid<D>,
    kernel: Kernel,
    (a, h): (usize, f64),
    buf: &mut Vec<Candidate>,
) -> (f64, f64) {
    let mut rho = 0.0;
    let mut drho_dh = 0.0;
    grid.for_each_within_buffered(&p.x, &p.x[a], kernel.support() * h, buf, |j, _, r2| {
        let k = kernel.eval(r2.sqrt(), h, D);
        rho += p.m[j] * k.w;
        drho_dh += p.m[j] * k.dw_dh;
    });
    (rho, drho_dh)
}

/// Summation density with `h` either kept (`tolerance = None`) or solved with the density.
/// `h_cap` is the largest h the grid supports. `cancel` is polled every [`CANCEL_POLL`]
/// particles; once it answers `true` the pass skips the rest and returns
/// [`EngineError::Cancelled`].
#[allow(clippy::too_many_arguments)]
pub fn summation<const D: usize>(
    p: &mut Particles<D>,
    grid: &CellGrid<D>,
    kernel: Kernel,
    eta: f64,
    tolerance: Option<f64>,
    h_cap: f64,
    step: u64,
    cancel: Cancel<'_>,
) -> Result<DensityPass, EngineError> {
    let d = D as f64;
    let n = p.n_real;
    let pr: &Particles<D> = p;
    // Set by the first poll that sees the cancellation; every particle after it is skipped.
    let stopped = AtomicBool::new(false);
    let solved: Vec<Result<Solved, EngineError>> = (0..n)
        .into_par_iter()
        .map_init(Vec::new, |buf, a| {
            if a.is_multiple_of(CANCEL_POLL) && cancel.requested() {
                stopped.store(true, Ordering::Relaxed);
            }
            if stopped.load(Ordering::Relaxed) {
                return Err(EngineError::Cancelled { step });
            }
            let Some(tol) = tolerance else {
                let (rho, _) = sums(pr, grid, kernel, (a, pr.h[a]), buf);
                return Ok(Solved {
                    rho,
                    h: pr.h[a],
                    omega: 1.0,
                    wants: None,
                });
            };
            let m = pr.m[a];
            let mut h = pr.h[a].min(h_cap);
            for _ in 0..MAX_ITERATIONS {
                let (rho, drho_dh) = sums(pr, grid, kernel, (a, h), buf);
                let rho_h = m * (eta / h).powi(D as i32);
                let f = rho - rho_h;
                let fp = drho_dh + d * rho_h / h;
                let mut h_new = if fp > 0.0 && fp.is_finite() {
                    h - f / fp
                } else {
                    f64::NAN
                };
                // Outside a trust region, fall back to the fixed-point update, which always
                // moves towards the root.
                if !(h_new > 0.8 * h && h_new < 1.25 * h) {
                    h_new = within(eta * (m / rho).powf(1.0 / d), 0.8 * h, 1.25 * h);
                }
                if (h_new - h).abs() <= tol * h {
                    let omega = 1.0 + h / (d * rho) * drho_dh;
                    return Ok(Solved {
                        rho,
                        h,
                        omega,
                        wants: None,
                    });
                }
                if h_new > h_cap {
                    return Ok(Solved {
                        rho,
                        h,
                        omega: 1.0,
                        wants: Some(h_new),
                    });
                }
                h = h_new;
            }
            Err(EngineError::SmoothingLength {
                step,
                particle: a,
                iterations: MAX_ITERATIONS,
                h,
            })
        })
        .collect();
    let mut wider: Option<f64> = None;
    for (a, s) in solved.into_iter().enumerate() {
        let s = s?;
        if let Some(w) = s.wants {
            wider = Some(wider.map_or(w, |x: f64| x.max(w)));
        }
        p.rho[a] = s.rho;
        p.h[a] = s.h;
        if !p.omega.is_empty() {
            p.omega[a] = s.omega;
        }
    }
    Ok(match wider {
        Some(h) => DensityPass::NeedsWiderGrid { h },
        None => DensityPass::Done,
    })
}

/// Divides each density by its Shepard sum `Σ_b (m_b/ρ_b) W_ab(h_a)`; ghosts must carry their
/// parents' densities.
pub fn shepard<const D: usize>(p: &mut Particles<D>, grid: &CellGrid<D>, kernel: Kernel) {
    let pr: &Particles<D> = p;
    let norm: Vec<f64> = (0..pr.n_real)
        .into_par_iter()
        .map_init(Vec::new, |buf, a| {
            let h = pr.h[a];
            let mut s = 0.0;
            grid.for_each_within_buffered(
                &pr.x,
                &pr.x[a],
                kernel.support() * h,
                buf,
                |j, _, r2| {
                    s += pr.m[j] / pr.rho[j] * kernel.w(r2.sqrt(), h, D);
                },
            );
            s
        })
        .collect();
    for (a, s) in norm.into_iter().enumerate() {
        p.rho[a] /= s;
    }
}

/// Re-initialises a continuity density by the Shepard-normalised summation
/// `ρ_a = Σ_b m_b W_ab / Σ_b (m_b/ρ_b) W_ab` (Colagrossi & Landrini 2003), which removes the
/// drift of an integrated density while keeping the total mass.
pub fn shepard_reinit<const D: usize>(p: &mut Particles<D>, grid: &CellGrid<D>, kernel: Kernel) {
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..pr.n_real)
        .into_par_iter()
        .map(|a| {
            let h = pr.h[a];
            let (mut num, mut den) = (0.0, 0.0);
            grid.for_each_within(&pr.x, &pr.x[a], kernel.support() * h, |j, _, r2| {
                let w = kernel.w(r2.sqrt(), h, D);
                num += pr.m[j] * w;
                den += pr.m[j] / pr.rho[j] * w;
            });
            num / den
        })
        .collect();
    p.rho[..rho.len()].copy_from_slice(&rho);
}
