//! The pair loop: symmetric momentum equation with grad-h terms, the internal-energy equation,
//! the continuity equation, and whichever viscosity, conductivity and body force the scene
//! enables (docs/numerics.md, "Equations of motion"; Price 2012 eq. 35 and 38):
//!
//! `dv_a/dt = −Σ_b m_b [P_a/(Ω_a ρ_a²) ∇_a W_ab(h_a) + P_b/(Ω_b ρ_b²) ∇_a W_ab(h_b) + Π_ab ∇_a W̄_ab] + g`
//! `du_a/dt = P_a/(Ω_a ρ_a²) Σ_b m_b v_ab·∇_a W_ab(h_a) + ½ Σ_b m_b Π_ab v_ab·∇_a W̄_ab + conductivity`
//! `dρ_a/dt = Σ_b m_b v_ab·∇_a W̄_ab`
//!
//! with `∇_a W̄ = ½(∇_a W(h_a) + ∇_a W(h_b))`. With a viscosity switch, `Π_ab` takes
//! `ᾱ_ab = ½(α_a + α_b)` and the pass also yields `dα_a/dt` from `∇·v_a = −(1/ρ_a) Σ_b m_b
//! v_ab·∇_a W̄_ab`; likewise a conductivity switch's `ᾱ_u,ab` and `dα_u,a/dt` from
//! `∇²u_a = 2 Σ_b (m_b/ρ_b)(u_a − u_b) F̄_ab/|r_ab|`. Each pair term is antisymmetric in a and b, so
//! linear momentum, angular momentum and total energy are conserved up to round-off and the
//! time integration error.

use rayon::prelude::*;

use crate::cancel::Cancel;
use crate::kernel::Kernel;
use crate::neighbours::{Candidate, CellGrid};
use crate::particles::{cut, Particles, Vector};
use crate::physics::{PairState, Terms, TransportVelocity, WallSlip};

/// Rates of one fluid particle.
#[derive(Debug, Clone, Copy)]
struct Rates<const D: usize> {
    a: Vector<D>,
    du: f64,
    drho: f64,
    v_sig: f64,
    neighbours: u32,
    xsph: Vector<D>,
    dalpha: f64,
    dalpha_u: f64,
    a_transport: Vector<D>,
    dp: f64,
}

/// Computes `a`, `du`, `drho`, `dalpha` (when allocated), `v_sig` and the neighbour counts of the fluid
/// particles from the state in `p` and the velocities `vel` (fluid and ghosts). Each task polls
/// `cancel` first and, once it is requested, leaves its particles' rates as they were: the
/// caller checks `cancel` afterwards and abandons the evaluation.
pub fn compute<const D: usize>(
    p: &mut Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms,
    cancel: Cancel<'_>,
) {
    let pr: &Particles<D> = p;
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
    // The loop is compiled once per combination of the optional term groups (energy equation,
    // EDAC, and the rarer rest), chosen here once per evaluation, so that a scene pays nothing
    // per pair for the groups it does not enable.
    let extra = terms.viscosity_switch.is_some()
        || terms.conductivity.is_some()
        || terms.conductivity_switch.is_some()
        || terms.physical_viscosity.is_some()
        || terms.delta_sph.is_some()
        || terms.xsph.is_some()
        || terms.transport.is_some();
    // Fixed h (every particle's the same, as in the liquid presets): no second kernel, no
    // per-pair h_b, one radius test.
    let fixed_h = grid.has_one_h();
    let rates_of: RunRates<D> = match (!pr.u.is_empty(), terms.edac.is_some(), extra, fixed_h) {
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
    };
    let mut out = RateArrays::take(p);
    let ctx = PairLoop {
        pr: p,
        vel,
        grid,
        kernel,
        terms,
        f: &f,
        unit: &unit,
    };
    // Each task computes a run of particles and stores their rates straight into its own
    // slices of the rate arrays, taken out of `p` meanwhile (the loop reads none of them).
    out.runs(RUN)
        .into_par_iter()
        .for_each_init(Vec::new, |buf, mut run| {
            if !cancel.requested() {
                rates_of(&ctx, buf, &mut run);
            }
        });
    out.restore(p);
}

/// Fluid particles per task of the pair loop: enough to amortise a task, few enough to balance.
const RUN: usize = 128;

/// The arrays the pair loop writes, out of the particles while it runs (empty when a scene
/// lacks them, as in [`Particles`]).
struct RateArrays<const D: usize> {
    a: Vec<Vector<D>>,
    du: Vec<f64>,
    drho: Vec<f64>,
    v_sig: Vec<f64>,
    neighbours: Vec<u32>,
    xsph: Vec<Vector<D>>,
    dalpha: Vec<f64>,
    dalpha_u: Vec<f64>,
    a_transport: Vec<Vector<D>>,
    dp: Vec<f64>,
}

/// The rates of fluid particles `start..start + a.len()`, written by one task.
struct RateRun<'a, const D: usize> {
    start: usize,
    a: &'a mut [Vector<D>],
    du: &'a mut [f64],
    drho: &'a mut [f64],
    v_sig: &'a mut [f64],
    neighbours: &'a mut [u32],
    xsph: &'a mut [Vector<D>],
    dalpha: &'a mut [f64],
    dalpha_u: &'a mut [f64],
    a_transport: &'a mut [Vector<D>],
    dp: &'a mut [f64],
}

impl<const D: usize> RateArrays<D> {
    fn take(p: &mut Particles<D>) -> Self {
        use std::mem::take;
        RateArrays {
            a: take(&mut p.a),
            du: take(&mut p.du),
            drho: take(&mut p.drho),
            v_sig: take(&mut p.v_sig),
            neighbours: take(&mut p.neighbours),
            xsph: take(&mut p.xsph),
            dalpha: take(&mut p.dalpha),
            dalpha_u: take(&mut p.dalpha_u),
            a_transport: take(&mut p.a_transport),
            dp: take(&mut p.dp),
        }
    }

    fn restore(self, p: &mut Particles<D>) {
        p.a = self.a;
        p.du = self.du;
        p.drho = self.drho;
        p.v_sig = self.v_sig;
        p.neighbours = self.neighbours;
        p.xsph = self.xsph;
        p.dalpha = self.dalpha;
        p.dalpha_u = self.dalpha_u;
        p.a_transport = self.a_transport;
        p.dp = self.dp;
    }

    /// The arrays cut into runs of `len` particles.
    fn runs(&mut self, len: usize) -> Vec<RateRun<'_, D>> {
        let count = self.a.len().div_ceil(len);
        let mut du = cut(&mut self.du, len, count).into_iter();
        let mut drho = cut(&mut self.drho, len, count).into_iter();
        let mut xsph = cut(&mut self.xsph, len, count).into_iter();
        let mut dalpha = cut(&mut self.dalpha, len, count).into_iter();
        let mut dalpha_u = cut(&mut self.dalpha_u, len, count).into_iter();
        let mut a_transport = cut(&mut self.a_transport, len, count).into_iter();
        let mut dp = cut(&mut self.dp, len, count).into_iter();
        self.a
            .chunks_mut(len)
            .zip(self.v_sig.chunks_mut(len))
            .zip(self.neighbours.chunks_mut(len))
            .enumerate()
            .map(|(k, ((a, v_sig), neighbours))| RateRun {
                start: k * len,
                a,
                v_sig,
                neighbours,
                du: du.next().unwrap_or_default(),
                drho: drho.next().unwrap_or_default(),
                xsph: xsph.next().unwrap_or_default(),
                dalpha: dalpha.next().unwrap_or_default(),
                dalpha_u: dalpha_u.next().unwrap_or_default(),
                a_transport: a_transport.next().unwrap_or_default(),
                dp: dp.next().unwrap_or_default(),
            })
            .collect()
    }
}

impl<const D: usize> RateRun<'_, D> {
    #[inline(always)]
    fn store(&mut self, k: usize, r: Rates<D>) {
        self.a[k] = r.a;
        self.v_sig[k] = r.v_sig;
        self.neighbours[k] = r.neighbours;
        if !self.du.is_empty() {
            self.du[k] = r.du;
        }
        if !self.drho.is_empty() {
            self.drho[k] = r.drho;
        }
        if !self.xsph.is_empty() {
            self.xsph[k] = r.xsph;
        }
        if !self.dalpha.is_empty() {
            self.dalpha[k] = r.dalpha;
        }
        if !self.dalpha_u.is_empty() {
            self.dalpha_u[k] = r.dalpha_u;
        }
        if !self.a_transport.is_empty() {
            self.a_transport[k] = r.a_transport;
        }
        if !self.dp.is_empty() {
            self.dp[k] = r.dp;
        }
    }
}

/// One monomorphised [`run_rates`], picked once per evaluation.
type RunRates<const D: usize> = fn(&PairLoop<'_, D>, &mut Vec<Candidate<D>>, &mut RateRun<'_, D>);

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
    buf: &mut Vec<Candidate<D>>,
    run: &mut RateRun<'_, D>,
) {
    for k in 0..run.a.len() {
        let r = ctx.rates::<ENERGY, EDAC, EXTRA, FIXED_H>(buf, run.start + k);
        run.store(k, r);
    }
}

/// What the pair loop reads, for one evaluation.
struct PairLoop<'a, const D: usize> {
    pr: &'a Particles<D>,
    vel: &'a [Vector<D>],
    grid: &'a CellGrid<D>,
    kernel: Kernel,
    terms: &'a Terms,
    /// P/(Ω ρ²) of every particle.
    f: &'a [f64],
    /// 1/(Ω ρ²) of every particle (EDAC only).
    unit: &'a [f64],
}

impl<const D: usize> PairLoop<'_, D> {
    #[inline(always)]
    fn rates<const ENERGY: bool, const EDAC: bool, const EXTRA: bool, const FIXED_H: bool>(
        &self,
        buf: &mut Vec<Candidate<D>>,
        a: usize,
    ) -> Rates<D> {
        let PairLoop {
            pr,
            vel,
            grid,
            kernel,
            terms,
            f,
            unit,
        } = *self;
        let zeta = kernel.support();
        let (n_fluid, n_persistent) = (pr.n_real, pr.n_persistent());
        let no_slip = terms.wall_slip == WallSlip::NoSlip;
        let switch = terms.viscosity_switch;
        let u_switch = terms.conductivity_switch;
        let edac = terms.edac;
        // Every array indexed by a partner b, cut to one length: the first bounds check of b
        // then serves them all.
        let n = pr.len();
        let (h, rho, p, c, m, f, vel) = (
            &pr.h[..n],
            &pr.rho[..n],
            &pr.p[..n],
            &pr.c[..n],
            &pr.m[..n],
            &f[..n],
            &vel[..n],
        );
        let (ha, rho_a, pa, c_a, va) = (h[a], rho[a], p[a], c[a], vel[a]);
        let hinv_a = 1.0 / ha;
        // σ_d / h_a^(d+1), the part of ∂W/∂r(h_a) common to all of a's pairs.
        let dw_factor_a = kernel.dw_dr_factor(hinv_a, D);
        let support2_a = zeta * zeta * ha * ha;
        let fa = f[a];
        let mut acc = Vector::<D>::zeros();
        let mut du = 0.0;
        let mut drho = 0.0;
        let mut v_sig = c_a;
        let mut neighbours = 0u32;
        let mut xsph = Vector::<D>::zeros();
        // Σ_b m_b v_ab·∇_a W̄_ab = −ρ_a ∇·v_a, for the switch's source.
        let mut compression = 0.0;
        let mut laplacian_u = 0.0;
        let mut a_transport = Vector::<D>::zeros();
        // EDAC: dp/dt, the neighbourhood's pressure sum and count, and the gradient of
        // a unit pressure Σ_b m_b (g_a ∇W_a + g_b ∇W_b), g = 1/(Ω ρ²), that p̄_a scales.
        let mut dp = 0.0;
        let (mut p_sum, mut p_count) = (0.0, 0u32);
        let mut unit_gradient = Vector::<D>::zeros();
        grid.for_each_pair_buffered(&pr.x, &pr.x[a], ha, zeta, buf, |b, r_ab, r2| {
            let hb = if FIXED_H { ha } else { h[b] };
            if FIXED_H {
                // h_b = h_a: the pair radius is a's own, so every partner is a's neighbour.
                if r2 >= support2_a {
                    return;
                }
                neighbours += 1;
                if EDAC {
                    p_sum += p[b];
                    p_count += 1;
                }
            } else {
                let hmax = ha.max(hb);
                if r2 >= zeta * zeta * hmax * hmax {
                    return;
                }
                if r2 < support2_a {
                    neighbours += 1;
                    if EDAC {
                        p_sum += p[b];
                        p_count += 1;
                    }
                }
            }
            if r2 <= 0.0 {
                return; // self, or a coincident particle: no direction, no force
            }
            let r = r2.sqrt();
            let inv_r = 1.0 / r;
            let dwa = dw_factor_a * kernel.shape(r * hinv_a, D).1;
            // Equal smoothing lengths (fixed h): the same value, without a second kernel.
            let dwb = if FIXED_H || hb == ha {
                dwa
            } else {
                kernel.dw_dr(r, hb, D)
            };
            let f_mean = 0.5 * (dwa + dwb);
            let (rho_b, pb) = (rho[b], p[b]);
            let fb = f[b];
            let v_ab = va - vel[b];
            let vr = v_ab.dot(&r_ab);
            let m_b = m[b];
            let mut pi = 0.0;
            let needs_pair = terms.viscosity.is_some() || (EXTRA && terms.conductivity.is_some());
            if needs_pair {
                let s = PairState {
                    vr,
                    r2,
                    h_a: ha,
                    h_b: hb,
                    h_mean: 0.5 * (ha + hb),
                    rho_a,
                    rho_b,
                    rho_mean: 0.5 * (rho_a + rho_b),
                    c_a,
                    c_b: c[b],
                    c_mean: 0.5 * (c_a + c[b]),
                    p_a: pa,
                    p_b: pb,
                    u_a: if ENERGY { pr.u[a] } else { 0.0 },
                    u_b: if ENERGY { pr.u[b] } else { 0.0 },
                };
                if let Some(visc) = &terms.viscosity {
                    pi = if EXTRA && switch.is_some() {
                        // A wall particle has no α of its own: the pair takes the fluid's.
                        let alpha_b = if b >= n_fluid && b < n_persistent {
                            pr.alpha[a]
                        } else {
                            pr.alpha[b]
                        };
                        visc.with_alpha(0.5 * (pr.alpha[a] + alpha_b)).pi(&s)
                    } else {
                        visc.pi(&s)
                    };
                }
                if let Some(cond) = terms.conductivity.as_ref().filter(|_| EXTRA) {
                    du += m_b
                        * if EXTRA && u_switch.is_some() {
                            let alpha_b = if b >= n_fluid && b < n_persistent {
                                pr.alpha_u[a]
                            } else {
                                pr.alpha_u[b]
                            };
                            laplacian_u += 2.0 * m_b / rho_b * (s.u_a - s.u_b) * f_mean / r;
                            cond.with_alpha_u(0.5 * (pr.alpha_u[a] + alpha_b))
                                .du(&s, f_mean)
                        } else {
                            cond.du(&s, f_mean)
                        };
                }
            }
            let scalar = fa * dwa + fb * dwb + pi * f_mean;
            acc -= (m_b * scalar * inv_r) * r_ab;
            let vr_over_r = vr * inv_r;
            if let Some(e) = edac.as_ref().filter(|_| EDAC) {
                unit_gradient += (m_b * (unit[a] * dwa + unit[b] * dwb) * inv_r) * r_ab;
                let h_mean = 0.5 * (ha + hb);
                dp += e.dp(
                    m_b,
                    rho_a,
                    rho_b,
                    pa,
                    pb,
                    f_mean * vr_over_r,
                    r2,
                    f_mean,
                    h_mean,
                );
            }
            if ENERGY {
                du += m_b * (fa * dwa + 0.5 * pi * f_mean) * vr_over_r;
            }
            drho += m_b * f_mean * vr_over_r;
            if EXTRA && switch.is_some() {
                compression += m_b * f_mean * vr_over_r;
            }
            let is_wall = b >= n_fluid && b < n_persistent;
            let h_mean = 0.5 * (ha + hb);
            if let Some(visc) = terms.physical_viscosity.as_ref().filter(|_| EXTRA) {
                // Against a wall: its no-slip velocity, or nothing when the wall is free-slip.
                let v_b = if is_wall {
                    no_slip.then(|| pr.v_wall[b - n_fluid])
                } else {
                    Some(vel[b])
                };
                if let Some(v_b) = v_b {
                    acc += (m_b * visc.factor(rho_a, rho_b, r2, f_mean, h_mean)) * (va - v_b);
                }
            }
            if EXTRA && !is_wall {
                if let Some(delta) = &terms.delta_sph {
                    drho += delta.drho(rho_a, rho_b, m_b, r, f_mean, h_mean);
                }
                if terms.xsph.is_some() {
                    let w = kernel.w(r, h_mean, D);
                    xsph += (m_b / (0.5 * (rho_a + rho_b)) * w) * (vel[b] - va);
                }
            }
            if let Some(tv) = terms.transport.as_ref().filter(|_| EXTRA) {
                let grad = (f_mean * inv_r) * r_ab;
                a_transport += tv.background(m_b, rho_a, rho_b, &grad);
                // Walls and ghosts do not drift: their stress is zero.
                let shift_b = if b < n_fluid {
                    pr.v_shift[b]
                } else {
                    Vector::zeros()
                };
                acc += TransportVelocity::stress(
                    m_b,
                    rho_a,
                    rho_b,
                    &va,
                    &vel[b],
                    &pr.v_shift[a],
                    &shift_b,
                    &grad,
                );
            }
            // Plain comparisons (one minsd/maxsd each) rather than f64::min/max, whose NaN
            // handling costs a few instructions per pair. They differ for NaN only: a NaN
            // candidate is skipped as before; a NaN c_a now stays in v_sig (f64::max dropped
            // it), so the CFL step is NaN and the run stops with its named error.
            let w = if vr_over_r < 0.0 { vr_over_r } else { 0.0 };
            let v_sig_ab = 0.5 * (c_a + c[b]) - w;
            if v_sig_ab > v_sig {
                v_sig = v_sig_ab;
            }
        });
        if EDAC && p_count > 0 {
            // p − p̄_a in place of p on both sides of the pressure gradient.
            acc += (p_sum / f64::from(p_count)) * unit_gradient;
        }
        if let Some(g) = terms.gravity {
            acc += g.vector::<D>();
        }
        let dalpha = match switch.filter(|_| EXTRA) {
            Some(sw) => sw.rate(pr.alpha[a], -compression / rho_a, ha, c_a),
            None => 0.0,
        };
        let dalpha_u = match u_switch.filter(|_| EXTRA) {
            Some(sw) => sw.rate(pr.alpha_u[a], laplacian_u, pr.u[a], ha, c_a),
            None => 0.0,
        };
        Rates {
            a: acc,
            du,
            drho,
            v_sig,
            neighbours,
            xsph,
            dalpha,
            dalpha_u,
            a_transport,
            dp,
        }
    }
}
