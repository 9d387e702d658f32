//! What the pair loop computes once per particle a ([`Own`]) and once per pair a–b ([`Pair`]),
//! and that every term reads instead of recomputing it.

use crate::kernel::Kernel;
use crate::vector::Vector;

/// Particle a of the pair loop, read once before its pairs.
#[derive(Debug, Clone, Copy)]
pub struct Own<const D: usize> {
    pub index: usize,
    pub h: f64,
    pub rho: f64,
    pub p: f64,
    /// Sound speed.
    pub c: f64,
    /// Specific internal energy (0 without an energy equation).
    pub u: f64,
    /// `P/(Ω ρ²)`.
    pub f: f64,
    pub v: Vector<D>,
}

/// One pair a–b at distance r > 0 within reach, computed once and read by every term.
#[derive(Debug, Clone, Copy)]
pub struct Pair<const D: usize> {
    /// The partner's index.
    pub b: usize,
    /// Whether b is a wall particle (neither fluid nor ghost).
    pub b_is_wall: bool,
    /// Whether b is a fluid particle.
    pub b_is_fluid: bool,
    /// `r_ab = x_a − x_b` (minimum image), `|r_ab|²`, `|r_ab|`, `1/|r_ab|`.
    pub r_ab: Vector<D>,
    pub r2: f64,
    pub r: f64,
    pub inv_r: f64,
    /// `∂W/∂r` at h_a and at h_b, and their mean `F̄_ab`: `∇_a W̄_ab = F̄_ab r_ab / r`.
    pub dwa: f64,
    pub dwb: f64,
    pub f_mean: f64,
    /// The velocities the forces use (predicted ones in the integrators' evaluations).
    pub v_a: Vector<D>,
    pub v_b: Vector<D>,
    pub v_ab: Vector<D>,
    /// `v_ab·r_ab` and `v_ab·r_ab / r`.
    pub vr: f64,
    pub vr_over_r: f64,
    pub m_b: f64,
    pub h_a: f64,
    pub h_b: f64,
    pub h_mean: f64,
    pub rho_a: f64,
    pub rho_b: f64,
    pub rho_mean: f64,
    pub p_a: f64,
    pub p_b: f64,
    /// `P/(Ω ρ²)` of a and b, the grad-h pressure factors of the momentum equation.
    pub f_a: f64,
    pub f_b: f64,
    pub c_a: f64,
    pub c_b: f64,
    pub c_mean: f64,
    /// Specific internal energies (0 without an energy equation).
    pub u_a: f64,
    pub u_b: f64,
}

/// Four pairs a–b of one particle a, one per lane, as the plain loop evaluates them
/// (`packed.rs`): the fields of [`Pair`] that its terms (an artificial viscosity, δ-SPH) read,
/// the same values.
#[derive(Debug, Clone, Copy)]
pub struct PairLanes<L> {
    pub r2: L,
    pub r: L,
    pub f_mean: L,
    pub m_b: L,
    pub vr: L,
    pub h_a: L,
    pub h_b: L,
    pub h_mean: L,
    pub rho_a: L,
    pub rho_b: L,
    pub rho_mean: L,
    pub c_a: L,
    pub c_b: L,
    pub c_mean: L,
}

impl<const D: usize> Default for Pair<D> {
    /// All zeros: a start for a test's pair.
    fn default() -> Self {
        let zero = Vector::zeros();
        Pair {
            b: 0,
            b_is_wall: false,
            b_is_fluid: true,
            r_ab: zero,
            r2: 0.0,
            r: 0.0,
            inv_r: 0.0,
            dwa: 0.0,
            dwb: 0.0,
            f_mean: 0.0,
            v_a: zero,
            v_b: zero,
            v_ab: zero,
            vr: 0.0,
            vr_over_r: 0.0,
            m_b: 0.0,
            h_a: 0.0,
            h_b: 0.0,
            h_mean: 0.0,
            rho_a: 0.0,
            rho_b: 0.0,
            rho_mean: 0.0,
            p_a: 0.0,
            p_b: 0.0,
            f_a: 0.0,
            f_b: 0.0,
            c_a: 0.0,
            c_b: 0.0,
            c_mean: 0.0,
            u_a: 0.0,
            u_b: 0.0,
        }
    }
}

/// Every array the pair loop indexes by a partner b, cut to one length `n` once per particle a,
/// so that the first bounds check of b serves them all.
pub(super) struct Partners<'a, const D: usize> {
    pub h: &'a [f64],
    pub rho: &'a [f64],
    pub p: &'a [f64],
    pub c: &'a [f64],
    pub m: &'a [f64],
    /// `P/(Ω ρ²)`.
    pub f: &'a [f64],
    pub vel: &'a [Vector<D>],
    /// Empty without an energy equation.
    pub u: &'a [f64],
    pub n_fluid: usize,
    pub n_persistent: usize,
}

/// What the pair loop keeps of particle a besides [`Own`]: the parts of its kernel gradient
/// common to all of its pairs.
#[derive(Debug, Clone, Copy)]
pub(super) struct OwnKernel {
    pub kernel: Kernel,
    pub hinv: f64,
    /// `σ_d / h_a^(d+1)`, the part of `∂W/∂r(h_a)` common to all of a's pairs.
    pub dw_factor: f64,
}

impl OwnKernel {
    pub fn of(kernel: Kernel, h: f64, d: usize) -> Self {
        let hinv = 1.0 / h;
        OwnKernel {
            kernel,
            hinv,
            dw_factor: kernel.dw_dr_factor(hinv, d),
        }
    }
}

impl<const D: usize> Partners<'_, D> {
    /// Particle a (`ENERGY`: the gas has u).
    #[inline(always)]
    pub fn own<const ENERGY: bool>(&self, a: usize) -> Own<D> {
        Own {
            index: a,
            h: self.h[a],
            rho: self.rho[a],
            p: self.p[a],
            c: self.c[a],
            u: if ENERGY { self.u[a] } else { 0.0 },
            f: self.f[a],
            v: self.vel[a],
        }
    }

    /// The pair of `a` with `b` at `r_ab` (`r2 > 0`), b's smoothing length `hb`.
    /// `FIXED_H`: every h is the same (no second kernel); `ENERGY`: the gas has u.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn pair<const FIXED_H: bool, const ENERGY: bool>(
        &self,
        a: &Own<D>,
        k: &OwnKernel,
        b: usize,
        r_ab: Vector<D>,
        r2: f64,
        hb: f64,
    ) -> Pair<D> {
        let ha = a.h;
        let r = r2.sqrt();
        let inv_r = 1.0 / r;
        let dwa = k.dw_factor * k.kernel.shape(r * k.hinv, D).1;
        // Equal smoothing lengths (fixed h): the same value, without a second kernel.
        let dwb = if FIXED_H || hb == ha {
            dwa
        } else {
            k.kernel.dw_dr(r, hb, D)
        };
        let (rho_b, c_b, v_b) = (self.rho[b], self.c[b], self.vel[b]);
        let v_ab = a.v - v_b;
        let vr = v_ab.dot(&r_ab);
        Pair {
            b,
            b_is_wall: b >= self.n_fluid && b < self.n_persistent,
            b_is_fluid: b < self.n_fluid,
            r_ab,
            r2,
            r,
            inv_r,
            dwa,
            dwb,
            // With one h the means are the values themselves: 0.5·(x + x) is x exactly
            // (short of overflow), so this skips the arithmetic without changing a bit.
            f_mean: if FIXED_H { dwa } else { 0.5 * (dwa + dwb) },
            v_a: a.v,
            v_b,
            v_ab,
            vr,
            vr_over_r: vr * inv_r,
            m_b: self.m[b],
            h_a: ha,
            h_b: hb,
            h_mean: if FIXED_H { ha } else { 0.5 * (ha + hb) },
            rho_a: a.rho,
            rho_b,
            rho_mean: 0.5 * (a.rho + rho_b),
            p_a: a.p,
            p_b: self.p[b],
            f_a: a.f,
            f_b: self.f[b],
            c_a: a.c,
            c_b,
            c_mean: 0.5 * (a.c + c_b),
            u_a: a.u,
            u_b: if ENERGY { self.u[b] } else { 0.0 },
        }
    }
}
