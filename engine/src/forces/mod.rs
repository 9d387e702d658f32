//! The pair loop: symmetric momentum equation with grad-h terms, the internal-energy equation,
//! the continuity equation, and whichever terms the scene enables (docs/numerics.md,
//! "Equations of motion"; Price 2012 eq. 35 and 38):
//!
//! `dv_a/dt = −Σ_b m_b [P_a/(Ω_a ρ_a²) ∇_a W_ab(h_a) + P_b/(Ω_b ρ_b²) ∇_a W_ab(h_b) + Π_ab ∇_a W̄_ab] + g`
//! `du_a/dt = P_a/(Ω_a ρ_a²) Σ_b m_b v_ab·∇_a W_ab(h_a) + ½ Σ_b m_b Π_ab v_ab·∇_a W̄_ab + conductivity`
//! `dρ_a/dt = Σ_b m_b v_ab·∇_a W̄_ab`
//!
//! with `∇_a W̄ = ½(∇_a W(h_a) + ∇_a W(h_b))`. Each pair term is antisymmetric in a and b, so
//! linear momentum, angular momentum and total energy are conserved up to round-off and the
//! time integration error.
//!
//! The terms own their pair code (`physics/*.rs`, through the traits of `term.rs`); this file
//! is the dispatch and the order in which they are called. That order is the contract of
//! bit-identical results, since float addition is not associative:
//! - `du`: the conductivity, then the energy equation;
//! - `a`: the fused pressure-and-Π scalar, then the physical viscosity, then the transport
//!   stress; after the pairs EDAC's mean pressure, then gravity;
//! - `dρ`: the continuity equation, then δ-SPH.

mod body_force;
pub use body_force::{body_forces, BodyForce};
mod packed;
pub mod pair;
mod rates;
pub mod term;
mod terms;

use rayon::prelude::*;

use wide::{f32x4, f64x4};

use crate::cancel::Cancel;
use crate::config::Precision;
use crate::kernel::Kernel;
use crate::lane::Lane;
use crate::neighbours::{Candidate, CellGrid};
use crate::particles::Particles;
use crate::physics::Terms;
use crate::vector::Vector;
use pair::{OwnKernel, Partners};
use terms::{extra_is_delta_only, has_extra, LoopTerms, RateArrays, RateRun, Rates};

/// Computes `a`, `du`, `drho`, `v_sig`, the neighbour counts and the terms' rates of the fluid
/// particles from the state in `p` and the velocities `vel` (fluid and ghosts). Each task
/// polls `cancel` first and, once it is requested, leaves its particles' rates as they were:
/// the caller checks `cancel` afterwards and abandons the evaluation. With
/// [`Precision::Mixed`] the plain loop's pairs are computed in f32 ([`plain_loop_refusal`]
/// says why a scene cannot have it).
#[allow(clippy::too_many_arguments)]
pub fn compute<const D: usize>(
    p: &mut Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms,
    precision: Precision,
    cancel: Cancel<'_>,
) {
    compute_with(
        p,
        vel,
        grid,
        kernel,
        terms,
        cancel,
        Lanes::Packed(precision),
    );
}

/// Why the pairs of a scene with `terms` (on a grid of one h or not) cannot take the plain
/// loop of `packed.rs`, the one loop with [`Precision::Mixed`]; `None` when they can.
pub fn plain_loop_refusal(terms: &Terms, one_h: bool) -> Option<&'static str> {
    if terms.edac.is_some() {
        Some("the EDAC pressure equation")
    } else if has_extra(terms) && !extra_is_delta_only(terms) {
        Some(
            "a term other than δ-SPH (a switch, conductivity, physical viscosity, XSPH or the \
             transport velocity)",
        )
    } else if !one_h {
        Some(
            "particles of different smoothing lengths (an adaptive h, or solid faces whose \
             lattice was stretched to fit the domain)",
        )
    } else {
        None
    }
}

/// Whether the plain combination's pairs are evaluated four at a time (`packed.rs`), in lanes
/// of the given precision, or one by one (the reference the packed loop is tested against).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lanes {
    Packed(Precision),
    #[cfg_attr(not(test), allow(dead_code))]
    Scalar,
}

/// [`compute`], with the plain combination's loop `lanes`.
fn compute_with<const D: usize>(
    p: &mut Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms,
    cancel: Cancel<'_>,
    lanes: Lanes,
) {
    let (unit, f) = pressure_factors(p, terms);
    let rates_of = pick(
        !p.u.is_empty(),
        terms.edac.is_some(),
        has_extra(terms),
        plain_loop_refusal(terms, grid.has_one_h()).is_none(),
        grid.has_one_h(),
        lanes,
    );
    let mut out = RateArrays::take(p);
    let pr: &Particles<D> = p;
    let ctx = PairLoop {
        pr,
        vel,
        grid,
        kernel,
        f: &f,
        terms: LoopTerms::of(terms, pr, kernel, &unit),
    };
    // Each task computes a run of particles and stores their rates straight into its own
    // slices of the rate arrays, taken out of `p` meanwhile (the loop reads none of them).
    out.runs(pr.n_real, RUN)
        .into_par_iter()
        .for_each_init(Vec::new, |buf, mut run| {
            if !cancel.requested() {
                rates_of(&ctx, buf, &mut run);
            }
        });
    out.restore(p);
}

/// EDAC's `1/(Ω ρ²)` of every particle (empty without EDAC) and `P/(Ω ρ²)`, once per
/// evaluation rather than once per pair.
fn pressure_factors<const D: usize>(pr: &Particles<D>, terms: &Terms) -> (Vec<f64>, Vec<f64>) {
    let has_omega = !pr.omega.is_empty();
    // 1/(Ω ρ²) of every particle (EDAC only) and P/(Ω ρ²), once per evaluation rather than once
    // per pair.
    let unit: Vec<f64> = if terms.edac.is_some() {
        (0..pr.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| {
                let omega = if has_omega { pr.omega[i] } else { 1.0 };
                1.0 / (omega * pr.rho[i] * pr.rho[i])
            })
            .collect()
    } else {
        Vec::new()
    };
    let f: Vec<f64> = (0..pr.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let omega = if has_omega { pr.omega[i] } else { 1.0 };
            pr.p[i] / (omega * pr.rho[i] * pr.rho[i])
        })
        .collect();
    (unit, f)
}

/// Fluid particles per task of the pair loop: enough to amortise a task, few enough to balance.
const RUN: usize = 128;

/// One monomorphised [`run_rates`], picked once per evaluation.
type RunRates<const D: usize> = fn(&PairLoop<'_, D>, &mut Vec<Candidate>, &mut RateRun<'_, D>);

/// The loop compiled for this combination of the optional term groups (energy equation, EDAC,
/// the rarer rest) and of fixed h (every particle's the same, as in the liquid presets: no
/// second kernel, no per-pair h_b, one radius test), so that a scene pays nothing per pair for
/// the groups it does not enable. The plain combination (neither EDAC nor the rest but
/// δ-SPH, one h: `plain`) evaluates its pairs four at a time (`packed.rs`) unless `lanes`
/// says otherwise.
fn pick<const D: usize>(
    energy: bool,
    edac: bool,
    extra: bool,
    plain: bool,
    fixed_h: bool,
    lanes: Lanes,
) -> RunRates<D> {
    match lanes {
        Lanes::Packed(Precision::F64) if plain => return packed_rates::<f64x4, D>(energy, extra),
        Lanes::Packed(Precision::Mixed) if plain => return packed_rates::<f32x4, D>(energy, extra),
        _ => {}
    }
    match (energy, edac, extra, fixed_h) {
        (false, false, false, false) => run_rates::<D, false, false, false, false>,
        (false, false, false, true) => run_rates::<D, false, false, false, true>,
        (false, false, true, false) => run_rates::<D, false, false, true, false>,
        (false, false, true, true) => run_rates::<D, false, false, true, true>,
        (false, true, false, false) => run_rates::<D, false, true, false, false>,
        (false, true, false, true) => run_rates::<D, false, true, false, true>,
        (false, true, true, false) => run_rates::<D, false, true, true, false>,
        (false, true, true, true) => run_rates::<D, false, true, true, true>,
        (true, false, false, false) => run_rates::<D, true, false, false, false>,
        (true, false, false, true) => run_rates::<D, true, false, false, true>,
        (true, false, true, false) => run_rates::<D, true, false, true, false>,
        (true, false, true, true) => run_rates::<D, true, false, true, true>,
        (true, true, false, false) => run_rates::<D, true, true, false, false>,
        (true, true, false, true) => run_rates::<D, true, true, false, true>,
        (true, true, true, false) => run_rates::<D, true, true, true, false>,
        (true, true, true, true) => run_rates::<D, true, true, true, true>,
    }
}

/// The plain loop in lanes `L`, compiled for the energy equation and δ-SPH (`extra`) or not.
fn packed_rates<L: Lane, const D: usize>(energy: bool, extra: bool) -> RunRates<D> {
    match (energy, extra) {
        (false, false) => packed::run_rates::<L, D, false, false>,
        (false, true) => packed::run_rates::<L, D, false, true>,
        (true, false) => packed::run_rates::<L, D, true, false>,
        (true, true) => packed::run_rates::<L, D, true, true>,
    }
}

/// The rates of the fluid particles of `run`. `ENERGY`: the energy equation (and the
/// conductivity reads `u`); `EDAC`: EDAC's pressure equation and mean pressure; `EXTRA`: the
/// switches, conductivity, physical viscosity, δ-SPH, XSPH and transport velocity. A term
/// whose group is off is compiled out; one that is on still checks its own `Option`.
fn run_rates<
    const D: usize,
    const ENERGY: bool,
    const EDAC: bool,
    const EXTRA: bool,
    const FIXED_H: bool,
>(
    ctx: &PairLoop<'_, D>,
    buf: &mut Vec<Candidate>,
    run: &mut RateRun<'_, D>,
) {
    for k in 0..run.len {
        let r = ctx.rates::<ENERGY, EDAC, EXTRA, FIXED_H>(buf, run.start + k, |_| true);
        run.store(k, r);
    }
}

/// What the pair loop reads, for one evaluation.
struct PairLoop<'a, const D: usize> {
    pr: &'a Particles<D>,
    vel: &'a [Vector<D>],
    grid: &'a CellGrid<D>,
    kernel: Kernel,
    /// P/(Ω ρ²) of every particle.
    f: &'a [f64],
    terms: LoopTerms<'a, D>,
}

impl<const D: usize> PairLoop<'_, D> {
    /// The arrays indexed by a partner b, cut to the length of the first.
    #[inline(always)]
    fn partners<const ENERGY: bool>(&self) -> Partners<'_, D> {
        let pr = self.pr;
        let n = pr.len();
        Partners {
            h: &pr.h[..n],
            rho: &pr.rho[..n],
            p: &pr.p[..n],
            c: &pr.c[..n],
            m: &pr.m[..n],
            f: &self.f[..n],
            vel: &self.vel[..n],
            u: if ENERGY { &pr.u[..n] } else { &[] },
            n_fluid: pr.n_real,
            n_persistent: pr.n_persistent(),
        }
    }

    /// The rates of fluid particle `a`: the equations of motion, and the terms' hooks in the
    /// order of the module's contract. Only the pairs with the partners `pairs_with` keeps
    /// contribute (every partner still counts as a neighbour): the step keeps them all, a
    /// force probe one wall particle (`body_force.rs`).
    #[inline(always)]
    fn rates<const ENERGY: bool, const EDAC: bool, const EXTRA: bool, const FIXED_H: bool>(
        &self,
        buf: &mut Vec<Candidate>,
        a: usize,
        pairs_with: impl Fn(usize) -> bool,
    ) -> Rates<D> {
        let (pr, kernel, terms) = (self.pr, self.kernel, &self.terms);
        let zeta = kernel.support();
        let partners = self.partners::<ENERGY>();
        let own = partners.own::<ENERGY>(a);
        let k = OwnKernel::of(kernel, own.h, D);
        let support2_a = zeta * zeta * own.h * own.h;
        let mut r = Rates::<D>::start();
        r.v_sig = own.c;
        let mut on = terms.start::<EDAC, EXTRA>(&own);
        self.grid
            .for_each_pair_buffered(&pr.x, &pr.x[a], own.h, zeta, buf, |b, r_ab, r2| {
                let hb = if FIXED_H { own.h } else { partners.h[b] };
                // Whether b is a's own neighbour, once within the pair's reach.
                let own_neighbour = if FIXED_H {
                    // h_b = h_a: the pair radius is a's own, so every partner is a's neighbour.
                    if r2 >= support2_a {
                        return;
                    }
                    true
                } else {
                    let hmax = own.h.max(hb);
                    if r2 >= zeta * zeta * hmax * hmax {
                        return;
                    }
                    r2 < support2_a
                };
                if own_neighbour {
                    r.neighbours += 1;
                    on.neighbour(partners.p[b]);
                }
                if r2 <= 0.0 || !pairs_with(b) {
                    return; // self, or a coincident particle: no direction, no force
                }
                let pair = partners.pair::<FIXED_H, ENERGY>(&own, &k, b, r_ab, r2, hb);
                let pi = on.before_pressure(&pair, &mut r);
                // The pressure and Π in one scalar: splitting the sum would change its rounding.
                let scalar = pair.f_a * pair.dwa + pair.f_b * pair.dwb + pi * pair.f_mean;
                r.a -= (pair.m_b * scalar * pair.inv_r) * pair.r_ab;
                if ENERGY {
                    r.du +=
                        pair.m_b * (pair.f_a * pair.dwa + 0.5 * pi * pair.f_mean) * pair.vr_over_r;
                }
                r.drho += pair.m_b * pair.f_mean * pair.vr_over_r;
                on.after_pressure(&pair, &mut r);
                // Plain comparisons (one minsd/maxsd each) rather than f64::min/max, whose NaN
                // handling costs a few instructions per pair. They differ for NaN only: a NaN
                // candidate is skipped; a NaN c_a stays in v_sig, so the CFL step is NaN and
                // the run stops with its named error.
                let w = if pair.vr_over_r < 0.0 {
                    pair.vr_over_r
                } else {
                    0.0
                };
                let v_sig_ab = pair.c_mean - w;
                if v_sig_ab > r.v_sig {
                    r.v_sig = v_sig_ab;
                }
            });
        on.finish(terms, &own, &mut r);
        r
    }
}
