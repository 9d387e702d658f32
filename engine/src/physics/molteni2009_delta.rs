//! Density diffusion of the δ-SPH scheme (Molteni & Colagrossi 2009, eq. 9; Antuono et al.
//! 2010) for a density integrated by the continuity equation:
//!
//! `dρ_a/dt += 2 δ h̄ c0 Σ_b (ρ_a − ρ_b) / |r_ab| · ∂W_ab/∂r · m_b / ρ_b`,
//!
//! which damps the high-frequency pressure noise of weakly compressible SPH. δ ≈ 0.1. In a
//! hydrostatic column it also diffuses the physical density gradient slightly (Fourtakas 2019).

/// δ-SPH density diffusion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaSph {
    pub delta: f64,
    /// The sound speed c0 of the EOS.
    pub c0: f64,
}

impl DeltaSph {
    /// The pair's contribution to `dρ_a/dt`, `f_mean = ∂W/∂r` of the pair.
    #[inline]
    pub fn drho(&self, rho_a: f64, rho_b: f64, m_b: f64, r: f64, f_mean: f64, h_mean: f64) -> f64 {
        2.0 * self.delta * h_mean * self.c0 * (rho_a - rho_b) / r * f_mean * m_b / rho_b
    }
}
