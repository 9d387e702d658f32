//! The transport-velocity formulation of Adami, Hu & Adams (2013), J. Comput. Phys. 241, 292,
//! against the tensile instability of internal flows.
//!
//! Particles are advected with a transport velocity `ṽ_a = v_a + Δt/2 · â_a`, where
//!
//! `â_a = −p_b Σ_b m_b (1/ρ_a² + 1/ρ_b²) ∇_a W_ab`
//!
//! is the acceleration a constant background pressure `p_b` would give: zero on a regular
//! lattice, and pushing particles back towards one wherever the flow has clumped or stretched
//! them. The momentum equation keeps its own pressure (without `p_b`) and gains the divergence
//! of the stress `A = ρ v ⊗ (ṽ − v)` that advecting with `ṽ` instead of `v` introduces:
//!
//! `dv_a/dt += Σ_b m_b (A_a/ρ_a² + A_b/ρ_b²) · ∇_a W_ab`,
//! `A_a/ρ_a² · ∇W = v_a ((ṽ_a − v_a)·∇W) / ρ_a`.
//!
//! Both sums are written in the mass-weighted symmetric form of the rest of the pair loop; for
//! equal masses they are the paper's `(1/m_a) Σ_b (V_a² + V_b²) …` with `V = m/ρ`.

use crate::particles::Vector;

/// The transport-velocity correction with background pressure `p_b` > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportVelocity {
    pub background_pressure: f64,
}

impl TransportVelocity {
    /// The pair's contribution to `â_a`, given `∇_a W̄_ab = grad`.
    #[inline]
    pub fn background<const D: usize>(
        &self,
        m_b: f64,
        rho_a: f64,
        rho_b: f64,
        grad: &Vector<D>,
    ) -> Vector<D> {
        -(self.background_pressure * m_b * (1.0 / (rho_a * rho_a) + 1.0 / (rho_b * rho_b))) * grad
    }

    /// The pair's contribution of the stress `A` to `dv_a/dt`: `v` are the velocities and
    /// `shift = ṽ − v` the transport corrections of a and b.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn stress<const D: usize>(
        m_b: f64,
        rho_a: f64,
        rho_b: f64,
        v_a: &Vector<D>,
        v_b: &Vector<D>,
        shift_a: &Vector<D>,
        shift_b: &Vector<D>,
        grad: &Vector<D>,
    ) -> Vector<D> {
        m_b * (v_a * (shift_a.dot(grad) / rho_a) + v_b * (shift_b.dot(grad) / rho_b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The background term is antisymmetric (it conserves momentum when summed over pairs) and
    /// points down the gradient of the particle concentration.
    #[test]
    fn background_is_antisymmetric_and_repulsive() {
        let tv = TransportVelocity {
            background_pressure: 2.0,
        };
        // ∇_a W for b to the right of a points towards b (dW/dr < 0, r_ab = x_a − x_b < 0).
        let grad_a = Vector::<2>::new(0.3, 0.0);
        let on_a = tv.background(1.5, 1.0, 1.2, &grad_a);
        let on_b = tv.background(1.5, 1.2, 1.0, &(-grad_a));
        assert!((on_a + on_b).norm() < 1e-15);
        assert!(on_a[0] < 0.0, "a is pushed away from b: {on_a:?}");
    }

    #[test]
    fn stress_vanishes_without_shift() {
        let z = Vector::<2>::zeros();
        let v = Vector::<2>::new(1.0, 2.0);
        let g = Vector::<2>::new(0.5, -0.1);
        assert_eq!(
            TransportVelocity::stress(1.0, 1.0, 1.0, &v, &v, &z, &z, &g),
            z
        );
    }
}
