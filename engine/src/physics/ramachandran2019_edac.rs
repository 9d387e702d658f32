//! The entropically damped artificial compressibility (EDAC) scheme of Ramachandran & Puri
//! (2019), Computers & Fluids 179, 579, for weakly compressible liquids.
//!
//! The pressure is a particle variable of its own, not a function of the density. It evolves by
//! the artificial-compressibility equation with a diffusion that damps its acoustic noise:
//!
//! `dp_a/dt = −ρ_a c0² (∇·v)_a + ν_e (∇²p)_a`, `ν_e = α c0 h / 8`,
//!
//! `(∇·v)_a = −Σ_b (m_b/ρ_b) v_ab·∇_a W_ab`, `(∇²p)_a` in the Morris (1997) form.
//!
//! Why it helps: with the Tait equation, a 1 % error of the summation density on a distorted
//! lattice becomes a spurious pressure c0² δρ that, at c0 = 10 U, is as large as the flow's own
//! pressure (the Taylor–Green vortex breaks up so). EDAC's pressure only sees the velocity
//! divergence. Internal flows also take the mean pressure of each particle's neighbourhood out
//! of its pressure gradient (`p_a − p̄_a`, `p_b − p̄_a`), which removes the gradient's error on an
//! irregular lattice where the pressure level is large against its variation.

use super::morris1997_viscosity::LAPLACIAN_EPSILON;

/// EDAC with damping coefficient α (Ramachandran & Puri recommend 0.5) and sound speed c0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edac {
    pub alpha: f64,
    pub c0: f64,
}

impl Edac {
    /// The pressure diffusivity ν_e = α c0 h / 8.
    #[inline]
    pub fn diffusivity(&self, h: f64) -> f64 {
        self.alpha * self.c0 * h / 8.0
    }

    /// The pair's contribution to `dp_a/dt`, given `v_ab·∇_a W̄_ab = v_grad_w` and the pair's
    /// `F = ∂W/∂r` averaged (`f_mean`), so that `r_ab·∇_a W̄_ab = r F`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn dp(
        &self,
        m_b: f64,
        rho_a: f64,
        rho_b: f64,
        p_a: f64,
        p_b: f64,
        v_grad_w: f64,
        r2: f64,
        f_mean: f64,
        h_mean: f64,
    ) -> f64 {
        let compression = rho_a * self.c0 * self.c0 * (m_b / rho_b) * v_grad_w;
        // Morris's laplacian with the pair's harmonic mean of ν_e ρ, as for the viscosity.
        let nu = self.diffusivity(h_mean);
        let diffusion = m_b * nu * (rho_a + rho_b) * r2.sqrt() * f_mean
            / (rho_a * rho_b * (r2 + LAPLACIAN_EPSILON * h_mean * h_mean))
            * (p_a - p_b);
        compression + diffusion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair approaching (v_ab·∇W > 0: compression) raises the pressure; a higher pressure of a
    /// than of b at rest diffuses down (F < 0 for a decreasing kernel).
    #[test]
    fn compression_raises_and_diffusion_smooths_the_pressure() {
        let e = Edac {
            alpha: 0.5,
            c0: 10.0,
        };
        assert!(e.dp(1.0, 1.0, 1.0, 0.0, 0.0, 0.3, 0.01, -2.0, 0.1) > 0.0);
        let down = e.dp(1.0, 1.0, 1.0, 2.0, 1.0, 0.0, 0.01, -2.0, 0.1);
        let up = e.dp(1.0, 1.0, 1.0, 1.0, 2.0, 0.0, 0.01, -2.0, 0.1);
        assert!(down < 0.0 && (down + up).abs() < 1e-12, "{down} {up}");
    }

    #[test]
    fn diffusivity_is_alpha_c_h_over_8() {
        let e = Edac {
            alpha: 0.5,
            c0: 16.0,
        };
        assert!((e.diffusivity(0.1) - 0.1).abs() < 1e-15);
    }
}
