//! Density diffusion of the δ-SPH scheme (Molteni & Colagrossi 2009, eq. 9; Antuono et al.
//! 2010) for a density integrated by the continuity equation:
//!
//! `dρ_a/dt += 2 δ h̄ c0 Σ_b (ρ_a − ρ_b) / |r_ab| · ∂W_ab/∂r · m_b / ρ_b`,
//!
//! which damps the high-frequency pressure noise of weakly compressible SPH. δ ≈ 0.1. In a
//! hydrostatic column it also diffuses the physical density gradient slightly (Fourtakas 2019).

use crate::lane::Lane;

use crate::forces::pair::{Own, Pair, PairLanes};
use crate::forces::term::PairTerm;

/// δ-SPH density diffusion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaSph {
    pub delta: f64,
    /// The sound speed c0 of the EOS.
    pub c0: f64,
}

impl DeltaSph {
    /// The pair's contribution to `dρ_a/dt`.
    #[inline(always)]
    pub fn drho<const D: usize>(&self, s: &Pair<D>) -> f64 {
        2.0 * self.delta * s.h_mean * self.c0 * (s.rho_a - s.rho_b) / s.r * s.f_mean * s.m_b
            / s.rho_b
    }

    /// [`DeltaSph::drho`] of four pairs, one per lane: the same operations in the same order,
    /// so the same value bit for bit.
    #[inline(always)]
    pub fn drho_lanes<L: Lane>(&self, s: &PairLanes<L>) -> L {
        let c = L::splat;
        c(2.0) * c(self.delta) * s.h_mean * c(self.c0) * (s.rho_a - s.rho_b) / s.r
            * s.f_mean
            * s.m_b
            / s.rho_b
    }
}

impl<const D: usize> PairTerm<D> for DeltaSph {
    type Sums = ();
    /// The pair's contribution to `dρ_a/dt`; none from a wall particle, whose density is
    /// extrapolated, not evolved.
    type Gives = Option<f64>;
    type Rate = ();

    #[inline(always)]
    fn start(&self, _: &Own<D>) {}

    #[inline(always)]
    fn pair(&self, _: &mut (), pair: &Pair<D>) -> Option<f64> {
        (!pair.b_is_wall).then(|| self.drho(pair))
    }

    #[inline(always)]
    fn finish(&self, _: (), _: &Own<D>) {}
}
