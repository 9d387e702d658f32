//! Artificial thermal conductivity of Price 2008 (JCP 227:10040, eq. 28 with the signal speed of
//! eq. 31), which smooths the internal energy across contact discontinuities so the pressure
//! stays continuous there:
//!
//! `du_a/dt += Σ_b m_b α_u v_sig,u (u_a − u_b) F̄_ab / ρ̄_ab`, `v_sig,u = sqrt(|P_a − P_b| / ρ̄_ab)`,
//!
//! where `F̄_ab = r̂_ab·∇_a W̄_ab ≤ 0`, so heat flows from the hotter particle to the colder. The
//! pair terms are antisymmetric: total energy is conserved.

use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Price2008 {
    pub alpha_u: f64,
}

impl Price2008 {
    /// The same term with coefficient `alpha_u` (a conductivity switch's `ᾱ_u,ab`).
    #[inline]
    pub fn with_alpha_u(&self, alpha_u: f64) -> Price2008 {
        Price2008 { alpha_u }
    }

    /// The pair's contribution to `du_a/dt`, without the factor `m_b`.
    #[inline(always)]
    pub fn du<const D: usize>(&self, s: &Pair<D>) -> f64 {
        let v_sig = ((s.p_a - s.p_b).abs() / s.rho_mean).sqrt();
        self.alpha_u * v_sig * (s.u_a - s.u_b) * s.f_mean / s.rho_mean
    }
}

impl<const D: usize> PairTerm<D> for Price2008 {
    type Sums = ();
    /// The pair's contribution to `du_a/dt`.
    type Gives = f64;
    type Rate = ();

    #[inline(always)]
    fn start(&self, _: &Own<D>) {}

    #[inline(always)]
    fn pair(&self, _: &mut (), pair: &Pair<D>) -> f64 {
        pair.m_b * self.du(pair)
    }

    #[inline(always)]
    fn finish(&self, _: (), _: &Own<D>) {}
}
