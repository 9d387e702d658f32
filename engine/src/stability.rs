//! Detecting an unstable run while its numbers are still finite, so that it stops with
//! [`EngineError::Unstable`] and a reason instead of writing garbage (or NaN) frames.
//!
//! Two detectors, each costing one pass over quantities the step computes anyway:
//!
//! - **Energy growth.** A closed scene (ideal gas with its energy equation, no gravity, no wall
//!   particles, no physical viscosity, no XSPH) conserves the total energy `Σ m (½v² + u)`
//!   exactly in time-continuous SPH; the integrators keep it to `O(Δt²)`: ≲ 1e-3 on sod_1d up to
//!   a Courant number of 0.8 (`validation/tests/extreme_stability.rs`). An unstable step pumps
//!   energy in: the drift jumps twentyfold per 0.1 of Courant number beyond the edge
//!   (1.3e-2 at 0.9, 6e-2 at 1.0, 0.64 at 1.2). A growth above [`ENERGY_GROWTH_LIMIT`] of the
//!   initial energy stops the run. Losses are not flagged: artificial viscosity turns kinetic
//!   energy into heat and conserves the sum, so a loss means a dissipative term, not a blow-up.
//! - **A fixed step beyond the stability limit.** With `time.dt` set, the step never adapts;
//!   before each step its Courant number `Δt v_sig,a / h_a` and acceleration number
//!   `Δt sqrt(|a_a| / h_a)` are measured, and either above 1 (the widest the adaptive step may
//!   be, `time.cfl ≤ 1`) stops the run before the step is taken.

use crate::config::Config;
use crate::diagnostics::Diagnostics;
use crate::error::EngineError;
use crate::particles::Particles;
use crate::physics::Eos;

/// Largest growth of the total energy of a closed scene, relative to its initial energy.
pub const ENERGY_GROWTH_LIMIT: f64 = 0.01;

/// The initial energy of a scene that conserves energy, to compare every step with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EnergyWatch {
    initial: f64,
}

impl EnergyWatch {
    /// A watch when the scene of `cfg` with `n_wall` wall particles conserves its total
    /// energy `initial` (> 0), `None` otherwise.
    pub(crate) fn new<const D: usize>(
        cfg: &Config<D>,
        n_wall: usize,
        initial: f64,
    ) -> Option<Self> {
        let t = &cfg.terms;
        let closed = matches!(t.eos, Eos::IdealGas(_))
            && t.gravity.is_none()
            && t.physical_viscosity.is_none()
            && t.xsph.is_none()
            && n_wall == 0;
        (closed && initial.is_finite() && initial > 0.0).then_some(EnergyWatch { initial })
    }

    /// Fails when the energy of `d` exceeds the initial one by more than the limit.
    pub(crate) fn check(&self, d: &Diagnostics) -> Result<(), EngineError> {
        let growth = (d.total_energy - self.initial) / self.initial;
        if growth > ENERGY_GROWTH_LIMIT {
            return Err(EngineError::Unstable {
                step: d.step,
                quantity: "total energy",
                reason: format!(
                    "the total energy grew by {:.3} % since t = 0 (from {:.6e} to {:.6e}); \
                     a stable run of this closed scene conserves it to within {} %",
                    100.0 * growth,
                    self.initial,
                    d.total_energy,
                    100.0 * ENERGY_GROWTH_LIMIT
                ),
            });
        }
        Ok(())
    }
}

/// Fails when the fixed step `dt`, about to be taken as step `step`, exceeds the Courant or
/// acceleration limit at factor 1 for some particle (from the last force evaluation).
pub(crate) fn check_fixed_step<const D: usize>(
    p: &Particles<D>,
    dt: f64,
    step: u64,
) -> Result<(), EngineError> {
    let mut worst = (0.0_f64, 0usize, "Courant");
    for i in 0..p.n_real {
        let courant = dt * p.v_sig[i] / p.h[i];
        let accel = dt * (p.a[i].norm() / p.h[i]).sqrt();
        for (number, what) in [(courant, "Courant"), (accel, "acceleration")] {
            if number > worst.0 {
                worst = (number, i, what);
            }
        }
    }
    let (number, particle, what) = worst;
    if number > 1.0 {
        return Err(EngineError::Unstable {
            step,
            quantity: "time step",
            reason: format!(
                "the fixed time step {dt:e} has {what} number {number:.3} at particle \
                 {particle} (at most 1 is stable); use a smaller time.dt or leave it out for \
                 the adaptive step"
            ),
        });
    }
    Ok(())
}
