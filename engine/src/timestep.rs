//! The time step: the minimum over particles of the CFL and acceleration limits (docs/numerics.md,
//! "Time integration"; Monaghan 1992 §10):
//!
//! `Δt_CFL = C h_a / v_sig,a`, `v_sig,a = max_b ½(c_a + c_b) − min(0, v_ab·r̂_ab)` (the notes'
//! signal velocity), and `Δt_acc = C_a sqrt(h_a / |a_a|)`. A fixed step overrides both.
//! With a physical viscosity ν the viscous limit `Δt ≤ 0.125 h²/ν` joins (Morris 1997).

use rayon::prelude::*;

use crate::config::TimeControl;
use crate::particles::Particles;
use crate::physics::Terms;

/// A proposed step and which particle and limit set it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimit {
    pub dt: f64,
    pub particle: usize,
    pub limiter: &'static str,
}

/// The next time step from the last force evaluation.
pub fn next<const D: usize>(p: &Particles<D>, time: &TimeControl, terms: &Terms) -> StepLimit {
    if let Some(dt) = time.fixed_dt {
        return StepLimit {
            dt,
            particle: 0,
            limiter: "fixed",
        };
    }
    // The tightest limit of each fixed chunk, in parallel, then of the chunks in order with the
    // serial pass's rule (the earlier of equal limits, the later NaN): the same step and
    // particle for any number of threads.
    (0..p.n_real.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| tightest(p, time, terms, c * CHUNK..((c + 1) * CHUNK).min(p.n_real)))
        .collect::<Vec<_>>()
        .into_iter()
        .fold(UNLIMITED, tighter)
}

/// No limit yet: what [`tightest`] starts from.
pub(crate) const UNLIMITED: StepLimit = StepLimit {
    dt: f64::INFINITY,
    particle: 0,
    limiter: "cfl",
};

/// The tighter of the limits of two consecutive chunks (the earlier of equal limits, the
/// later NaN), so that chunk limits combined in order give the serial pass's.
pub(crate) fn tighter(best: StepLimit, c: StepLimit) -> StepLimit {
    if c.dt < best.dt || c.dt.is_nan() {
        c
    } else {
        best
    }
}

/// Particles per chunk of [`next`]'s parallel minimum.
pub(crate) const CHUNK: usize = 1024;

/// The tightest limit of the particles in `range`, in one serial pass.
#[inline(never)]
pub(crate) fn tightest<const D: usize>(
    p: &Particles<D>,
    time: &TimeControl,
    terms: &Terms,
    range: std::ops::Range<usize>,
) -> StepLimit {
    let mut best = UNLIMITED;
    for i in range {
        let h = p.h[i];
        let cfl = time.cfl * h / p.v_sig[i];
        if cfl < best.dt || cfl.is_nan() {
            best = StepLimit {
                dt: cfl,
                particle: i,
                limiter: "cfl",
            };
        }
        if let Some(visc) = &terms.physical_viscosity {
            let dt = visc.dt_limit(h);
            if dt < best.dt {
                best = StepLimit {
                    dt,
                    particle: i,
                    limiter: "viscous",
                };
            }
        }
        let a = p.a[i].norm();
        if a > 0.0 {
            let acc = time.acceleration_factor * (h / a).sqrt();
            if acc < best.dt || acc.is_nan() {
                best = StepLimit {
                    dt: acc,
                    particle: i,
                    limiter: "acceleration",
                };
            }
        }
    }
    best
}
