//! Laminar viscosity of Morris, Fox & Zhu 1997 (JCP 136:214, eq. 8; docs/numerics.md):
//!
//! `(ν∇²v)_a = Σ_b m_b (μ_a + μ_b) r_ab·∇_a W_ab / (ρ_a ρ_b (r_ab² + ε h̄²)) v_ab`, `μ = ρ ν`.
//!
//! ε only keeps a near-coincident pair finite (coincident particles are refused at set-up).
//! Morris et al. took ε = 0.01, which weakens the operator by r²/(r² + 0.01 h²): by 0.7 % on
//! the Taylor–Green mode of a 50² lattice with the quintic kernel at h = Δx (measured with
//! the operator on the lattice: 0.990 of the exact laplacian, 0.997 without ε), enough to put
//! the vortex's decay 1.5 % behind the exact one by t = 2. We take ε = 0.001.
//!
//! ν is the kinematic viscosity (m²/s). It conserves linear momentum exactly, angular momentum
//! only approximately. Against a wall particle, `v_b` is the no-slip velocity of Adami 2012.

/// The regularisation ε of `r² + ε h̄²` in the laplacians (this one and EDAC's).
pub const LAPLACIAN_EPSILON: f64 = 0.001;

/// Morris 1997 viscosity with kinematic viscosity ν.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Morris1997 {
    pub nu: f64,
}

impl Morris1997 {
    /// The scalar factor multiplying `v_ab` in the acceleration of `a` (without `m_b`), given
    /// `F = ∂W/∂r` averaged over the pair, so `r_ab·∇_a W_ab = r F`.
    #[inline]
    pub fn factor(&self, rho_a: f64, rho_b: f64, r2: f64, f_mean: f64, h_mean: f64) -> f64 {
        let mu_sum = self.nu * (rho_a + rho_b);
        mu_sum * r2.sqrt() * f_mean / (rho_a * rho_b * (r2 + LAPLACIAN_EPSILON * h_mean * h_mean))
    }

    /// The viscous time-step limit `Δt ≤ 0.125 h² / ν`.
    pub fn dt_limit(&self, h: f64) -> f64 {
        0.125 * h * h / self.nu
    }
}
