//! Tait / Cole equation of state for weakly compressible liquids (Monaghan 1994; docs/numerics.md,
//! "Equations of state"):
//!
//! `P = B [(ρ/ρ0)^γ − 1] + P_b`, `B = ρ0 c0² / γ`, `c = c0 (ρ/ρ0)^{(γ−1)/2}`,
//!
//! γ = 7, c0 ≥ 10 × the fastest flow speed so that density varies by ≲ 1 %. The background
//! pressure `P_b` keeps the pressure positive where a scheme needs it (transport velocity).

/// The Tait equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    pub rho0: f64,
    pub c0: f64,
    pub gamma: f64,
    pub background_pressure: f64,
}

impl Tait {
    /// The stiffness B = ρ0 c0² / γ.
    pub fn b(&self) -> f64 {
        self.rho0 * self.c0 * self.c0 / self.gamma
    }

    /// `x^(γ−1)`; γ is an integer in practice (7), so repeated products rather than `pow`.
    #[inline]
    fn pow_gamma_minus_1(&self, x: f64) -> f64 {
        let g1 = self.gamma - 1.0;
        if g1.fract() == 0.0 && g1.abs() <= 16.0 {
            x.powi(g1 as i32)
        } else {
            x.powf(g1)
        }
    }

    /// (P, c) at density ρ.
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        let r = rho / self.rho0;
        let rg1 = self.pow_gamma_minus_1(r);
        let p = self.b() * (rg1 * r - 1.0) + self.background_pressure;
        (p, self.c0 * rg1.max(0.0).sqrt())
    }

    /// The density at pressure `p` (the inverse of the EOS), floored at 1 % of ρ0 so a wall
    /// particle in tension never gets a non-physical density.
    pub fn density(&self, p: f64) -> f64 {
        let x = ((p - self.background_pressure) / self.b() + 1.0).max(1e-2f64.powf(self.gamma));
        self.rho0 * x.powf(1.0 / self.gamma)
    }

    /// Specific elastic energy `e(ρ) = ∫_{ρ0}^{ρ} (P − P_b)/ρ'² dρ'`, so that kinetic + potential
    /// + elastic energy is the conserved total of the inviscid equations.
    pub fn elastic_energy(&self, rho: f64) -> f64 {
        let (g, r0) = (self.gamma, self.rho0);
        let b = self.b();
        let r0g1 = self.pow_gamma_minus_1(r0);
        b / (r0g1 * r0 * (g - 1.0)) * (self.pow_gamma_minus_1(rho) - r0g1)
            + b * (1.0 / rho - 1.0 / r0)
    }
}
