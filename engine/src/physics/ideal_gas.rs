//! Ideal-gas equation of state: `P = (γ − 1) ρ u`, `c = sqrt(γ P / ρ)` (docs/numerics.md,
//! "Equations of state").
//! Units: P in the case's pressure unit, u specific (per unit mass), c a speed.

/// An ideal gas with adiabatic index γ > 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    pub gamma: f64,
}

impl IdealGas {
    /// (P, c) from density and specific internal energy.
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, u: f64) -> (f64, f64) {
        let p = (self.gamma - 1.0) * rho * u;
        (p, (self.gamma * p / rho).max(0.0).sqrt())
    }

    /// The specific internal energy giving pressure `p` at density `rho`.
    pub fn internal_energy(&self, rho: f64, p: f64) -> f64 {
        p / ((self.gamma - 1.0) * rho)
    }
}
