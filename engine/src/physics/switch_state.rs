//! The state of a switch that gives each particle its own coefficient (the viscosity's α,
//! `morris_monaghan1997_switch.rs`; the conductivity's α_u, `price2008_conductivity_switch.rs`).

use super::state::{Rated, TermState};
use crate::checkpoint::StateVisitor;
use crate::error::EngineError;

/// Each particle's coefficient and, for the fluid, its rate from the last pair loop.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchState {
    /// The coefficient of every particle: fluid, walls and ghosts, so that pairs can average it
    /// (a wall's stays at its start value: its pairs take the fluid's).
    pub alpha: Vec<f64>,
    /// `dα/dt` of the fluid particles.
    pub dalpha: Vec<f64>,
    /// `[α_min, α_max]`.
    pub bounds: (f64, f64),
}

impl SwitchState {
    /// Every one of `total` particles at `start`, no rate yet for the first `n` (the fluid).
    pub fn new(n: usize, total: usize, start: f64, bounds: (f64, f64)) -> Self {
        SwitchState {
            alpha: vec![start; total],
            dalpha: vec![0.0; n],
            bounds,
        }
    }
}

impl<const D: usize> TermState<D> for SwitchState {
    fn remove_ghosts(&mut self, n_persistent: usize) {
        self.alpha.truncate(n_persistent);
    }

    fn push_ghost(&mut self, of: usize) {
        self.alpha.push(self.alpha[of]);
    }

    fn refresh_ghosts(&mut self, first: usize, ghost_of: &[u32]) {
        for (k, &of) in ghost_of.iter().enumerate() {
            self.alpha[first + k] = self.alpha[of as usize];
        }
    }

    fn rated<'a>(&'a mut self, _: &mut Option<&'a mut [f64]>) -> Option<Rated<'a>> {
        Some(Rated {
            value: &mut self.alpha[..self.dalpha.len()],
            rate: &self.dalpha,
            bounds: Some(self.bounds),
        })
    }

    fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        visitor.reals("alpha", 1, &mut self.alpha)?;
        visitor.reals("dalpha", 1, &mut self.dalpha)
    }

    fn lengths_fit(&self, n_fluid: usize, n_persistent: usize) -> bool {
        self.alpha.len() == n_persistent && self.dalpha.len() == n_fluid
    }

    fn bytes(&self) -> usize {
        (self.alpha.capacity() + self.dalpha.capacity()) * std::mem::size_of::<f64>()
    }
}
