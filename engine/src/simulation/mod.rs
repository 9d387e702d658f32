//! One simulation in `D` dimensions: the state, and its accessors. The engine does no I/O and
//! is deterministic for any thread count. The rest is one file per concept: `setup.rs` (the
//! initial state), `step.rs` (a step and its end-of-step checks and limit), `evaluation.rs`
//! (the density, EOS, wall and force evaluation the integrators call), `checks.rs` (the
//! failure checks of the fluid particles).

mod checks;
mod evaluation;
mod probes;
mod setup;
mod step;
mod wall_bodies;

use crate::config::Config;
use crate::diagnostics::{self, Diagnostics};
use crate::neighbours::CellGrid;
use crate::particles::Particles;
use crate::stability::EnergyWatch;
use crate::timestep::StepLimit;
use crate::timing::PhaseTimes;
use crate::wall_motion::WallMotion;

pub use setup::{InitialParticles, InitialThermo, NO_BODY};
pub use wall_bodies::WallBodies;

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Simulation<const D: usize> {
    pub(crate) cfg: Config<D>,
    pub(crate) p: Particles<D>,
    pub(crate) grid: Option<CellGrid<D>>,
    pub(crate) step: u64,
    pub(crate) t: f64,
    pub(crate) last_dt: f64,
    pub(crate) next: StepLimit,
    /// Width of the wall ghost band of the current grid: the largest support it serves.
    pub(crate) band: f64,
    /// The initial energy, when the scene conserves it (`stability.rs`).
    pub(crate) energy_watch: Option<EnergyWatch>,
    pub(crate) timing: PhaseTimes,
    /// The moving wall blocks, if any (`wall_motion.rs`).
    pub(crate) motion: Option<WallMotion<D>>,
    /// The body of each wall particle (`InitialParticles::wall_body`), fixed for the run.
    pub(crate) wall_body: WallBodies,
}

impl<const D: usize> Simulation<D> {
    pub fn config(&self) -> &Config<D> {
        &self.cfg
    }

    /// The particle state; fluid particles are `0..n_real`, then ghosts.
    pub fn particles(&self) -> &Particles<D> {
        &self.p
    }

    /// Whether any wall block moves (`wall_motion.rs`): otherwise the walls stay where they
    /// started for the whole run.
    pub fn walls_move(&self) -> bool {
        self.motion.is_some()
    }

    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Wall time per phase and the pair count, accumulated since the simulation was built.
    pub fn phase_times(&self) -> &PhaseTimes {
        &self.timing
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    /// True once the end time is reached.
    pub fn finished(&self) -> bool {
        self.t >= self.cfg.numerics.time.end * (1.0 - 1e-12)
    }

    /// The diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        diagnostics::measure(
            &self.p,
            &self.cfg.terms.eos,
            self.cfg.terms.gravity.map(|g| g.vector::<D>()).as_ref(),
            self.step,
            self.t,
            self.last_dt,
        )
    }
}
