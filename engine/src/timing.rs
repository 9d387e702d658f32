//! Wall time spent in each phase of a step, accumulated over the run (for `sph bench` and
//! profiling). One `Instant::now()` pair per phase per step: tens of nanoseconds against
//! milliseconds of pair loops, so it is always on.

use std::time::{Duration, Instant};

/// Accumulated phase times and work counts since the simulation was built (the set-up's own
/// density and force evaluation included).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// Ghost particles, the cell grid, the per-cell h and the ghost-state refresh.
    pub neighbour_search: Duration,
    /// Density (summation or its Shepard corrections) and the equation of state.
    pub density: Duration,
    /// Wall particle states extrapolated from the fluid.
    pub walls: Duration,
    /// The pair loop of the momentum, energy and continuity equations.
    pub forces: Duration,
    /// Everything else inside a step: the integrator's updates and bookkeeping.
    pub integration: Duration,
    /// Checks, the next time step and the per-step diagnostics.
    pub diagnostics: Duration,
    /// Steps taken.
    pub steps: u64,
    /// Force evaluations.
    pub force_evaluations: u64,
    /// Ordered pairs `(a, b)`, `a ≠ b`, within the support of `a`, summed over every force
    /// evaluation: the pair interactions the force loop evaluated.
    pub pairs: u64,
}

impl PhaseTimes {
    /// The sum of every phase.
    pub fn total(&self) -> Duration {
        self.neighbour_search
            + self.density
            + self.walls
            + self.forces
            + self.integration
            + self.diagnostics
    }

    /// `(name, time)` for every phase, in step order.
    pub fn phases(&self) -> [(&'static str, Duration); 6] {
        [
            ("neighbour_search", self.neighbour_search),
            ("density", self.density),
            ("walls", self.walls),
            ("forces", self.forces),
            ("integration", self.integration),
            ("diagnostics", self.diagnostics),
        ]
    }

    /// The phases accumulated since `earlier` (a copy taken before).
    pub fn since(&self, earlier: &PhaseTimes) -> PhaseTimes {
        PhaseTimes {
            neighbour_search: self.neighbour_search - earlier.neighbour_search,
            density: self.density - earlier.density,
            walls: self.walls - earlier.walls,
            forces: self.forces - earlier.forces,
            integration: self.integration - earlier.integration,
            diagnostics: self.diagnostics - earlier.diagnostics,
            steps: self.steps - earlier.steps,
            force_evaluations: self.force_evaluations - earlier.force_evaluations,
            pairs: self.pairs - earlier.pairs,
        }
    }
}

/// Adds the time since `start` to `slot` and returns the time it added.
#[inline]
pub(crate) fn add_since(slot: &mut Duration, start: Instant) -> Duration {
    let d = start.elapsed();
    *slot += d;
    d
}
