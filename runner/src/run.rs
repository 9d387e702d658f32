//! The job runner: drives the engine from a case to its end, hands every step's diagnostics
//! and every frame to an [`Observer`], and summarises the run. `sph run` uses it in-process; the
//! server will drive the same code, so there is one path from case to results.

use std::time::{Duration, Instant};

use sph_engine::reference::{ShockTube, ShockTubeErrors};
use sph_engine::{AnySimulation, Diagnostics, EngineError, Frame, PhaseTimes};
use sph_proto::{Case, DiagnosticsRecord, StatusRecord};

use crate::records::diagnostics_record;

use crate::scene::{reference_from_case, scene_from_case};

/// Why an observer could not take what it was given (a full disk, say); it stops the run.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Receives what a run produces, in order.
pub trait Observer {
    /// Every step's diagnostics, from step 0 (the initial state), steps contiguous.
    fn on_diagnostics(&mut self, _d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Full frames of the fluid particles: at t = 0, every `frame_interval`, and at the end.
    fn on_frame(&mut self, _f: &Frame) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Status changes of the job (`running`, then the terminal status), from [`crate::run_job`].
    fn on_status(&mut self, _s: &StatusRecord) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Polled every step: `true` stops the run (cancellation).
    fn cancelled(&self) -> bool {
        false
    }
    /// Why a stop asked by [`Observer::cancelled`] is not a cancellation: with `Some(reason)`
    /// the job ends `failed` with that error (a server shutting down) instead of `cancelled`.
    fn stop_reason(&self) -> Option<String> {
        None
    }
}

/// An observer that ignores everything.
#[derive(Debug, Default)]
pub struct Quiet;
impl Observer for Quiet {}

/// What a finished run measured.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// Fluid particles.
    pub particles: usize,
    /// Wall (boundary) particles.
    pub wall_particles: usize,
    pub steps: u64,
    pub wall: Duration,
    /// Building the simulation: particles, the first density and forces.
    pub setup: Duration,
    /// The engine's phase times over the steps (the set-up excluded).
    pub phases: PhaseTimes,
    /// Making the output frames and handing them to the observer (recording).
    pub recording: Duration,
    pub first: Diagnostics,
    pub last: Diagnostics,
    pub final_frame: Frame,
    pub shock_tube: Option<ShockTubeErrors>,
    /// The errors against the case's reference, whatever it is (shock tube, hydrostatic,
    /// channel flow, dam break), primary first.
    pub reference: Option<crate::reference::ReferenceReport>,
}

impl RunSummary {
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall.as_secs_f64().max(1e-9)
    }

    /// `(E_end − E_0) / max(|E_0|, |E_end|)` ([`DiagnosticsRecord::energy_drift_since`]).
    pub fn energy_drift(&self) -> f64 {
        diagnostics_record(&self.last).energy_drift_since(&diagnostics_record(&self.first))
    }

    /// `|P_end − P_0|`, the change of total linear momentum (walls exchange momentum with the
    /// fluid, so this is zero only for periodic scenes).
    pub fn momentum_change(&self) -> f64 {
        diagnostics_record(&self.last).momentum_change_since(&diagnostics_record(&self.first))
    }
}

/// Why a run did not finish.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Engine(#[from] EngineError),
    #[error("{0}")]
    Reference(String),
    #[error("cancelled at step {step}")]
    Cancelled { step: u64 },
    #[error("output failed: {0}")]
    Output(ObserverError),
}

/// Runs `case` to its end time.
pub fn run(case: &Case, observer: &mut dyn Observer) -> Result<RunSummary, RunError> {
    run_steps(case, observer, None)
}

/// Runs `case` to its end time, or for `steps` steps if that comes first.
pub fn run_steps(
    case: &Case,
    observer: &mut dyn Observer,
    steps: Option<u64>,
) -> Result<RunSummary, RunError> {
    let reference: Option<ShockTube> = reference_from_case(case).map_err(RunError::Reference)?;
    let started = Instant::now();
    let mut sim = AnySimulation::new(&scene_from_case(case))?;
    let setup = started.elapsed();
    let phases_before = sim.phase_times();
    let first = sim.diagnostics();
    observer
        .on_diagnostics(&diagnostics_record(&first))
        .map_err(RunError::Output)?;
    let mut recording = Duration::ZERO;
    let mut case_reference = crate::reference::RunReference::new(case);
    let t = Instant::now();
    let frame = output_frame(&sim)?;
    case_reference.observe(&frame);
    observer.on_frame(&frame).map_err(RunError::Output)?;
    recording += t.elapsed();
    let interval = case.output.frame_interval;
    let mut next_frame = interval;
    let mut last = first;
    let limit = steps.unwrap_or(u64::MAX);
    while !sim.finished() && sim.step_count() < limit {
        if observer.cancelled() {
            return Err(RunError::Cancelled {
                step: sim.step_count(),
            });
        }
        last = sim.step()?;
        observer
            .on_diagnostics(&diagnostics_record(&last))
            .map_err(RunError::Output)?;
        if sim.finished() || sim.step_count() >= limit {
            break;
        }
        if sim.time() >= next_frame * (1.0 - 1e-12) {
            let t = Instant::now();
            let frame = output_frame(&sim)?;
            case_reference.observe(&frame);
            observer.on_frame(&frame).map_err(RunError::Output)?;
            recording += t.elapsed();
            while next_frame <= sim.time() * (1.0 + 1e-12) {
                next_frame += interval;
            }
        }
    }
    let t = Instant::now();
    let final_frame = output_frame(&sim)?;
    case_reference.observe(&final_frame);
    observer.on_frame(&final_frame).map_err(RunError::Output)?;
    recording += t.elapsed();
    let wall = started.elapsed();
    Ok(RunSummary {
        particles: sim.particle_count(),
        wall_particles: sim.wall_count(),
        steps: sim.step_count(),
        wall,
        setup,
        phases: sim.phase_times().since(&phases_before),
        recording,
        first,
        last,
        shock_tube: reference.map(|r| r.errors(&final_frame)),
        reference: case_reference.report(&final_frame),
        final_frame,
    })
}

/// A frame with densities and pressures at the frame's own positions (the integrator keeps
/// half-step values), computed without changing the run.
fn output_frame(sim: &AnySimulation) -> Result<Frame, EngineError> {
    sim.refreshed_frame()
}
