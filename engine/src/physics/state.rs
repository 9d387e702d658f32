//! The one interface through which the particle store and the integrators handle a term's
//! per-particle state (a switch's coefficients, the transport velocity's shift, EDAC's dp/dt):
//! the term allocates it when the case enables the term (`TermStates::new` in `physics/mod.rs`),
//! the store carries it onto the ghosts, the pair loop writes its rates, and the integrators
//! advance it by them (`integrator.rs`).

use crate::checkpoint::StateVisitor;
use crate::error::EngineError;
use crate::vector::Vector;

/// Per-particle values the integrators advance by their rates like u: `value += dt · rate`,
/// then kept within `bounds` (a switch's coefficient: an explicit step across a strong shock
/// can overshoot the bound that the exact equation keeps).
#[derive(Debug)]
pub struct Rated<'a> {
    /// The fluid particles' values.
    pub value: &'a mut [f64],
    pub rate: &'a [f64],
    pub bounds: Option<(f64, f64)>,
}

/// A term's per-particle state. Every method but [`TermState::bytes`] does nothing unless the
/// state needs it.
pub trait TermState<const D: usize> {
    /// Keeps the entries of the fluid and wall particles (the first `n_persistent`).
    #[inline]
    fn remove_ghosts(&mut self, _n_persistent: usize) {}

    /// Appends the entry of a new ghost of particle `of`.
    #[inline]
    fn push_ghost(&mut self, _of: usize) {}

    /// Copies each ghost's parent entry onto it; the ghosts start at `first`.
    #[inline]
    fn refresh_ghosts(&mut self, _first: usize, _ghost_of: &[u32]) {}

    /// The values the integrators advance by a rate of the pair loop. A state whose rate is
    /// that of the particles' pressure (EDAC's) takes `pressure`.
    #[inline]
    fn rated<'a>(&'a mut self, _pressure: &mut Option<&'a mut [f64]>) -> Option<Rated<'a>> {
        None
    }

    /// Before the particles drift within a step `dt_step` long.
    #[inline]
    fn before_drift(&mut self, _dt_step: f64) {}

    /// Adds the term's correction to the drift velocity `v` of fluid particle `i`.
    #[inline]
    fn correct_drift(&self, _i: usize, _v: &mut Vector<D>) {}

    /// Hands every array of the state to a checkpoint's writer or reader (`checkpoint.rs`):
    /// whatever the next step reads of it.
    fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError>;

    /// Whether the arrays fit `n_fluid` fluid of `n_persistent` fluid and wall particles, the
    /// ghosts removed (a restored checkpoint is checked before it is stepped).
    fn lengths_fit(&self, n_fluid: usize, n_persistent: usize) -> bool;

    /// Bytes held (capacity), for memory reports.
    fn bytes(&self) -> usize;
}
