//! XSPH velocity smoothing of Monaghan 1989 (J. Comput. Phys. 82, 1): particles drift with
//!
//! `v̂_a = v_a + ε Σ_b m_b/ρ̄_ab (v_b − v_a) W_ab(h̄_ab)`, `ρ̄_ab = ½(ρ_a + ρ_b)`,
//!
//! which moves a particle with the mean velocity of its neighbourhood and keeps streams of
//! particles from interpenetrating; the momentum equation keeps `v`. The sum runs over fluid
//! particles and ghosts (wall particles do not drift).

use super::state::TermState;
use crate::checkpoint::{visit_vectors, StateVisitor};
use crate::error::EngineError;
use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;
use crate::kernel::Kernel;
use crate::vector::Vector;

/// The correction `Σ_b …` of each fluid particle from the last pair loop, and ε.
#[derive(Debug, Clone, PartialEq)]
pub struct XsphState<const D: usize> {
    pub epsilon: f64,
    pub correction: Vec<Vector<D>>,
}

impl<const D: usize> XsphState<D> {
    /// The state of `n` fluid particles with coefficient ε.
    pub fn new(epsilon: f64, n: usize) -> Self {
        XsphState {
            epsilon,
            correction: vec![Vector::zeros(); n],
        }
    }
}

impl<const D: usize> TermState<D> for XsphState<D> {
    #[inline(always)]
    fn correct_drift(&self, i: usize, v: &mut Vector<D>) {
        *v += self.epsilon * self.correction[i];
    }

    fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        visit_vectors(visitor, "correction", &mut self.correction)
    }

    fn lengths_fit(&self, n_fluid: usize, _: usize) -> bool {
        self.correction.len() == n_fluid
    }

    fn bytes(&self) -> usize {
        self.correction.capacity() * std::mem::size_of::<Vector<D>>()
    }
}

/// XSPH in one pair loop.
#[derive(Debug, Clone, Copy)]
pub struct XsphLoop {
    pub kernel: Kernel,
}

impl<const D: usize> PairTerm<D> for XsphLoop {
    /// The correction summed so far.
    type Sums = Vector<D>;
    type Gives = ();
    type Rate = Vector<D>;

    #[inline(always)]
    fn start(&self, _: &Own<D>) -> Vector<D> {
        Vector::zeros()
    }

    #[inline(always)]
    fn pair(&self, sum: &mut Vector<D>, pair: &Pair<D>) {
        if !pair.b_is_wall {
            let w = self.kernel.w(pair.r, pair.h_mean, D);
            *sum += (pair.m_b / (0.5 * (pair.rho_a + pair.rho_b)) * w) * (pair.v_b - pair.v_a);
        }
    }

    #[inline(always)]
    fn finish(&self, sum: Vector<D>, _: &Own<D>) -> Vector<D> {
        sum
    }
}
