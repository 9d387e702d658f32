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

use rayon::prelude::*;

use super::state::TermState;
use crate::checkpoint::{visit_vectors, StateVisitor};
use crate::error::EngineError;
use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;
use crate::particles::PAR_MIN_LEN;
use crate::vector::Vector;

/// The transport-velocity correction with background pressure `p_b` > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportVelocity {
    pub background_pressure: f64,
}

impl TransportVelocity {
    /// The pair's contribution to `â_a`, given `∇_a W̄_ab = grad`.
    #[inline(always)]
    pub fn background<const D: usize>(&self, s: &Pair<D>, grad: &Vector<D>) -> Vector<D> {
        let (rho_a, rho_b) = (s.rho_a, s.rho_b);
        -(self.background_pressure * s.m_b * (1.0 / (rho_a * rho_a) + 1.0 / (rho_b * rho_b))) * grad
    }

    /// The pair's contribution of the stress `A` to `dv_a/dt`: `shift = ṽ − v` are the
    /// transport corrections of a and b.
    #[inline(always)]
    pub fn stress<const D: usize>(
        s: &Pair<D>,
        shift_a: &Vector<D>,
        shift_b: &Vector<D>,
        grad: &Vector<D>,
    ) -> Vector<D> {
        s.m_b * (s.v_a * (shift_a.dot(grad) / s.rho_a) + s.v_b * (shift_b.dot(grad) / s.rho_b))
    }

    /// The state of `n` fluid particles: no correction yet.
    pub fn allocate<const D: usize>(&self, n: usize) -> TransportState<D> {
        TransportState {
            acceleration: vec![Vector::zeros(); n],
            shift: vec![Vector::zeros(); n],
        }
    }

    /// The correction in one pair loop, reading every fluid particle's shift from `state`.
    pub fn in_loop<'a, const D: usize>(
        &self,
        state: &'a TransportState<D>,
    ) -> TransportLoop<'a, D> {
        TransportLoop {
            tv: *self,
            shift: &state.shift,
        }
    }
}

/// Each fluid particle's background acceleration `â` from the last pair loop, and the shift
/// `ṽ − v = Δt/2 · â` of its last drift.
#[derive(Debug, Clone, PartialEq)]
pub struct TransportState<const D: usize> {
    pub acceleration: Vec<Vector<D>>,
    pub shift: Vec<Vector<D>>,
}

impl<const D: usize> TermState<D> for TransportState<D> {
    fn before_drift(&mut self, dt_step: f64) {
        self.shift
            .par_iter_mut()
            .zip(self.acceleration.par_iter())
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(s, a)| *s = (0.5 * dt_step) * a);
    }

    #[inline(always)]
    fn correct_drift(&self, i: usize, v: &mut Vector<D>) {
        *v += self.shift[i];
    }

    fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        visit_vectors(visitor, "acceleration", &mut self.acceleration)?;
        visit_vectors(visitor, "shift", &mut self.shift)
    }

    fn lengths_fit(&self, n_fluid: usize, _: usize) -> bool {
        self.acceleration.len() == n_fluid && self.shift.len() == n_fluid
    }

    fn bytes(&self) -> usize {
        (self.acceleration.capacity() + self.shift.capacity()) * std::mem::size_of::<Vector<D>>()
    }
}

/// The correction in one pair loop.
#[derive(Debug, Clone, Copy)]
pub struct TransportLoop<'a, const D: usize> {
    tv: TransportVelocity,
    shift: &'a [Vector<D>],
}

/// Particle a's shift and its background acceleration summed so far.
#[derive(Debug)]
pub struct TransportSums<const D: usize> {
    shift_a: Vector<D>,
    acceleration: Vector<D>,
}

impl<const D: usize> PairTerm<D> for TransportLoop<'_, D> {
    type Sums = TransportSums<D>;
    /// The stress's contribution to `dv_a/dt`.
    type Gives = Vector<D>;
    /// `â_a`.
    type Rate = Vector<D>;

    #[inline(always)]
    fn start(&self, a: &Own<D>) -> TransportSums<D> {
        TransportSums {
            shift_a: self.shift[a.index],
            acceleration: Vector::zeros(),
        }
    }

    #[inline(always)]
    fn pair(&self, s: &mut TransportSums<D>, pair: &Pair<D>) -> Vector<D> {
        let grad = (pair.f_mean * pair.inv_r) * pair.r_ab;
        s.acceleration += self.tv.background(pair, &grad);
        // Walls and ghosts do not drift: their stress is zero.
        let shift_b = if pair.b_is_fluid {
            self.shift[pair.b]
        } else {
            Vector::zeros()
        };
        TransportVelocity::stress(pair, &s.shift_a, &shift_b, &grad)
    }

    #[inline(always)]
    fn finish(&self, s: TransportSums<D>, _: &Own<D>) -> Vector<D> {
        s.acceleration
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
        let ab = Pair::<2> {
            m_b: 1.5,
            rho_a: 1.0,
            rho_b: 1.2,
            ..Pair::default()
        };
        let ba = Pair::<2> {
            rho_a: 1.2,
            rho_b: 1.0,
            ..ab
        };
        let on_a = tv.background(&ab, &grad_a);
        let on_b = tv.background(&ba, &(-grad_a));
        assert!((on_a + on_b).norm() < 1e-15);
        assert!(on_a[0] < 0.0, "a is pushed away from b: {on_a:?}");
    }

    #[test]
    fn stress_vanishes_without_shift() {
        let z = Vector::<2>::zeros();
        let v = Vector::<2>::new(1.0, 2.0);
        let g = Vector::<2>::new(0.5, -0.1);
        let pair = Pair {
            m_b: 1.0,
            rho_a: 1.0,
            rho_b: 1.0,
            v_a: v,
            v_b: v,
            ..Pair::default()
        };
        assert_eq!(TransportVelocity::stress(&pair, &z, &z, &g), z);
    }
}
