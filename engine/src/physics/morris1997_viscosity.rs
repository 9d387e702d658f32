//! Laminar viscosity of Morris, Fox & Zhu 1997 (JCP 136:214, eq. 8; NUMERICS.md):
//!
//! `(ν∇²v)_a = Σ_b m_b (μ_a + μ_b) r_ab·∇_a W_ab / (ρ_a ρ_b (r_ab² + 0.01 h̄²)) v_ab`, `μ = ρ ν`.
//!
//! ν is the kinematic viscosity (m²/s). It conserves linear momentum exactly, angular momentum
//! only approximately. Against a wall particle, `v_b` is the no-slip velocity of Adami 2012.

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
        mu_sum * r2.sqrt() * f_mean / (rho_a * rho_b * (r2 + 0.01 * h_mean * h_mean))
    }

    /// The viscous time-step limit `Δt ≤ 0.125 h² / ν`.
    pub fn dt_limit(&self, h: f64) -> f64 {
        0.125 * h * h / self.nu
    }
}
