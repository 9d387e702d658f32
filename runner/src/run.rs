//! The job runner: drives the engine from a case to its end, hands every step's diagnostics
//! and every frame to an [`Observer`], and summarises the run. `sph run` uses it in-process; the
//! server will drive the same code, so there is one path from case to results.

use std::borrow::Cow;
use std::time::{Duration, Instant};

use sph_engine::reference::ShockTubeErrors;
use sph_engine::{AnySimulation, Cancel, Diagnostics, EngineError, Frame, PhaseTimes};
use sph_proto::{Case, DiagnosticsRecord, ProbesRecord, StatusRecord};

use crate::checkpoint::{Checkpoint, CheckpointError, CheckpointSchedule, Due, Kind, Written};
use crate::frame_clock::FrameClock;
use crate::probes::Probes;
use crate::records::diagnostics_record;
use crate::reference::{CaseReference, ReferenceReport, RunReference};
use crate::resume::{Checkpointing, RunOptions, RunState, Start};
use crate::scene::scene_from_case;

/// Why an observer could not take what it was given (a full disk, say); it stops the run.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Receives what a run produces, in order. `Sync`, because the engine polls
/// [`Observer::cancelled`] from its worker threads inside a step.
pub trait Observer: Sync {
    /// Every step's diagnostics, from step 0 (the initial state), steps contiguous.
    fn on_diagnostics(&mut self, _d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Full frames of the fluid particles: at t = 0, every `frame_interval`, and at the end.
    fn on_frame(&mut self, _f: &Frame) -> Result<(), ObserverError> {
        Ok(())
    }
    /// The wall particles (the layers of `solid` faces and wall blocks; none for mirror walls),
    /// with their velocities: at t = 0, and again with the next output frame whenever their
    /// positions changed since they were last given.
    fn on_boundary(&mut self, _f: &Frame) -> Result<(), ObserverError> {
        Ok(())
    }
    /// The probes due at a step (`output.probes`): all of them at the run's first state, then
    /// each at its own k·interval, after the step's diagnostics.
    fn on_probes(&mut self, _r: &ProbesRecord) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Status changes of the job (`running`, then the terminal status), from [`crate::run_job`].
    fn on_status(&mut self, _s: &StatusRecord) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Polled between the passes of a step, inside its long passes (once per task of the
    /// density and pair loops, from any thread), in the set-up and around output: `true` stops
    /// the run (cancellation). Keep it cheap: an atomic load.
    fn cancelled(&self) -> bool {
        false
    }
    /// Why a stop asked by [`Observer::cancelled`] is not a cancellation: with `Some(reason)`
    /// the job ends `failed` with that error (a server shutting down) instead of `cancelled`.
    fn stop_reason(&self) -> Option<String> {
        None
    }
    /// Before a checkpoint is written: make what was given so far durable (the recorder flushes,
    /// so that a run resumed from this checkpoint finds every earlier step in the recording).
    fn before_checkpoint(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
    /// A checkpoint was written, of the state at simulation time `t`.
    fn on_checkpoint(&mut self, _written: &Written, _t: f64) {}
    /// Polled between steps: a cancellation asked for but not yet due inside a step
    /// ([`Observer::cancelled`]); the run stops at this step boundary, after a final checkpoint
    /// it can be continued from.
    fn cancel_pending(&self) -> bool {
        false
    }
    /// Polled between steps: `true` stops the run after a checkpoint, to be resumed from it
    /// ([`RunError::Suspended`]; a server shutting down).
    fn suspend_requested(&self) -> bool {
        false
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
    /// Making the output frames and the probe samples and handing them to the observer
    /// (recording).
    pub recording: Duration,
    pub first: Diagnostics,
    pub last: Diagnostics,
    pub final_frame: Frame<'static>,
    pub shock_tube: Option<ShockTubeErrors>,
    /// The errors against the case's reference, whatever it is (shock tube, hydrostatic,
    /// channel flow, dam break), primary first.
    pub reference: Option<ReferenceReport>,
    /// The reference the run was measured against, as the run built it (for a plot).
    pub case_reference: Option<CaseReference>,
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
    /// The wall-clock budget (`time.max_wall_seconds`) is spent; the run stopped after a
    /// checkpoint.
    #[error("paused at step {step} (t = {t}): the wall-clock budget is spent")]
    Paused { step: u64, t: f64 },
    /// Stopped after a checkpoint, to be resumed ([`Observer::suspend_requested`]).
    #[error("suspended at step {step} after a checkpoint")]
    Suspended { step: u64, t: f64 },
    #[error("{0}")]
    Checkpoint(CheckpointError),
    /// The checkpoint does not fit the case or is incomplete.
    #[error("cannot resume: {0}")]
    Resume(String),
}

impl RunError {
    /// The engine's cancellation is the run's.
    fn from_engine(e: EngineError) -> RunError {
        match e {
            EngineError::Cancelled { step } => RunError::Cancelled { step },
            e => RunError::Engine(e),
        }
    }
}

/// Gives the observer the wall particles at the start and whenever they moved since.
#[derive(Debug, Default)]
struct BoundaryWatch {
    /// Positions last given (empty when the walls never move: nothing to compare); `None`
    /// before the first.
    pub(crate) given: Option<Vec<[f64; 3]>>,
}

impl BoundaryWatch {
    fn offer(&mut self, sim: &AnySimulation, observer: &mut dyn Observer) -> Result<(), RunError> {
        if sim.wall_count() == 0 {
            return Ok(());
        }
        // Compared in place: a frame of the walls is built only to be given.
        if let Some(given) = &self.given {
            if !sim.walls_move() || sim.walls_at(given) {
                return Ok(());
            }
        }
        let frame = sim.boundary_frame();
        observer.on_boundary(&frame).map_err(RunError::Output)?;
        self.given = Some(Self::kept(sim, frame.x));
        Ok(())
    }

    /// The walls as a checkpointed run had last given them: where they are now.
    fn given_now(sim: &AnySimulation) -> BoundaryWatch {
        let given = if sim.walls_move() {
            sim.boundary_frame().x.into_owned()
        } else {
            Vec::new()
        };
        BoundaryWatch { given: Some(given) }
    }

    /// What is kept of positions given: nothing when the walls never move.
    fn kept(sim: &AnySimulation, x: Cow<'_, [[f64; 3]]>) -> Vec<[f64; 3]> {
        if sim.walls_move() {
            x.into_owned()
        } else {
            Vec::new()
        }
    }
}

/// Runs `case` to its end time.
pub fn run(case: &Case, observer: &mut dyn Observer) -> Result<RunSummary, RunError> {
    run_with(case, observer, RunOptions::default())
}

/// Runs `case` to its end time, or for `steps` steps if that comes first.
pub fn run_steps(
    case: &Case,
    observer: &mut dyn Observer,
    steps: Option<u64>,
) -> Result<RunSummary, RunError> {
    run_with(
        case,
        observer,
        RunOptions {
            stop_after_steps: steps,
            ..RunOptions::default()
        },
    )
}

/// Runs `case` as `options` say: from its blocks or from a checkpoint, writing checkpoints or
/// not. A restart hands the observer the steps after the checkpoint's, exactly as the run that
/// wrote it would have.
pub fn run_with(
    case: &Case,
    observer: &mut dyn Observer,
    options: RunOptions<'_>,
) -> Result<RunSummary, RunError> {
    // Built once: the run samples it, measures its final frame against it, and hands it on.
    let reference = RunReference::new(CaseReference::from_case(case).map_err(RunError::Reference)?);
    let started = Instant::now();
    let scene = scene_from_case(case);
    let mut sim = {
        let watching: &dyn Observer = observer;
        let poll = || watching.cancelled();
        AnySimulation::new_cancellable(&scene, Cancel::new(&poll)).map_err(RunError::from_engine)?
    };
    drop(scene);
    let mut out = Outputs {
        clock: FrameClock::new(0.0, case.output.frame_interval),
        walls: BoundaryWatch::default(),
        reference,
        recording: Duration::ZERO,
        probes: Probes::of(case),
    };
    restore(&mut sim, &options.start)?;
    let setup = started.elapsed();
    let phases_before = sim.phase_times();
    let first = match &options.start {
        Start::Restart(c) => {
            let state = RunState::from_image(&c.image).map_err(RunError::Resume)?;
            // The frames after the checkpoint's come at the times the run would have given
            // them; the first frame of a branch is its start.
            out.clock.next = state.frame_next;
            out.reference.set_history(state.history);
            if state.boundary_given {
                out.walls = BoundaryWatch::given_now(&sim);
            }
            if let Some(p) = out.probes.as_mut() {
                p.restore(state.probe_next.as_deref(), sim.time());
            }
            state.first
        }
        _ => {
            let first = sim.diagnostics();
            observer
                .on_diagnostics(&diagnostics_record(&first))
                .map_err(RunError::Output)?;
            out.frame(&sim, observer)?;
            out.probes(&sim, true, observer)?;
            first
        }
    };
    let mut checkpoints = options.checkpoints.map(|c| Checkpointer {
        schedule: CheckpointSchedule::new(
            case.output.checkpoint_interval,
            c.wall_interval,
            sim.time(),
        ),
        before_end_written: false,
        settings: c,
    });
    let max_wall = case.time.max_wall_seconds.map(Duration::from_secs_f64);
    let mut last = sim.diagnostics();
    let limit = options.stop_after_steps.unwrap_or(u64::MAX);
    while !sim.finished() && sim.step_count() < limit {
        // Built only when a checkpoint is written.
        let boundary_given = out.walls.given.is_some() && sim.wall_count() > 0;
        let state = || RunState {
            frame_next: out.clock.next,
            history: out.reference.history().to_vec(),
            first,
            boundary_given,
            probe_next: out.probes.as_ref().map(Probes::next),
        };
        let out_of_time = max_wall.is_some_and(|w| started.elapsed() >= w);
        between_steps(&mut checkpoints, &mut sim, state, out_of_time, observer)?;
        last = {
            let watching: &dyn Observer = observer;
            let poll = || watching.cancelled();
            sim.step_cancellable(Cancel::new(&poll))
                .map_err(RunError::from_engine)?
        };
        observer
            .on_diagnostics(&diagnostics_record(&last))
            .map_err(RunError::Output)?;
        out.probes(&sim, false, observer)?;
        if sim.finished() || sim.step_count() >= limit {
            break;
        }
        if out.clock.due(sim.time()) {
            out.frame(&sim, observer)?;
        }
    }
    let (particles, wall_particles, steps) =
        (sim.particle_count(), sim.wall_count(), sim.step_count());
    let phases = sim.phase_times().since(&phases_before);
    let final_frame = out.final_frame(sim, observer)?;
    let Outputs {
        reference,
        recording,
        ..
    } = out;
    Ok(RunSummary {
        particles,
        wall_particles,
        steps,
        wall: started.elapsed(),
        setup,
        phases,
        recording,
        first,
        last,
        shock_tube: reference
            .reference()
            .and_then(CaseReference::shock_tube)
            .map(|tube| tube.errors(&final_frame)),
        reference: reference.report(&final_frame),
        case_reference: reference.into_reference(),
        final_frame,
    })
}

/// What a run gives beside its diagnostics: its frames on their clock, the walls, the
/// reference's samples, and the time they took.
struct Outputs {
    clock: FrameClock,
    walls: BoundaryWatch,
    reference: RunReference,
    recording: Duration,
    /// The case's probes; none without.
    probes: Option<Probes>,
}

impl Outputs {
    /// An output frame now: to the reference and the observer, with the walls if they moved.
    /// The fluid frame is dropped before the walls are given, so that a fluid frame and a
    /// wall frame are never alive at once (the run's peak memory at its first frame).
    fn frame(&mut self, sim: &AnySimulation, observer: &mut dyn Observer) -> Result<(), RunError> {
        let t = Instant::now();
        drop(self.fluid_frame(sim, observer)?);
        self.walls_after_frame(sim, observer, t)
    }

    /// The last frame: the simulation refreshed in place (it is done with, so no copy is made
    /// for the frame), its fluid frame and walls as [`Self::frame`] gives them, then the
    /// simulation made into that frame for the run's summary, which owns the simulation's
    /// arrays instead of copying them: a copy would be the run's peak memory.
    fn final_frame(
        &mut self,
        mut sim: AnySimulation,
        observer: &mut dyn Observer,
    ) -> Result<Frame<'static>, RunError> {
        let t = Instant::now();
        {
            let watching: &dyn Observer = observer;
            let poll = || watching.cancelled();
            sim.refresh_state_cancellable(Cancel::new(&poll))
                .map_err(RunError::from_engine)?;
        }
        self.show(&sim.frame(), observer)?;
        self.walls_after_frame(&sim, observer, t)?;
        let t = Instant::now();
        let frame = sim.into_frame();
        self.recording += t.elapsed();
        Ok(frame)
    }

    /// The fluid's frame, to the reference and the observer.
    fn fluid_frame<'s>(
        &mut self,
        sim: &'s AnySimulation,
        observer: &mut dyn Observer,
    ) -> Result<Frame<'s>, RunError> {
        let frame = output_frame(sim, observer)?;
        self.show(&frame, observer)?;
        Ok(frame)
    }

    /// A fluid frame to the reference and the observer.
    fn show(&mut self, frame: &Frame, observer: &mut dyn Observer) -> Result<(), RunError> {
        self.reference.observe(frame);
        observer.on_frame(frame).map_err(RunError::Output)
    }

    /// After a frame begun at `t`: the walls if they moved, the time it took, the clock.
    fn walls_after_frame(
        &mut self,
        sim: &AnySimulation,
        observer: &mut dyn Observer,
        t: Instant,
    ) -> Result<(), RunError> {
        self.walls.offer(sim, observer)?;
        self.recording += t.elapsed();
        self.clock.passed(sim.time());
        Ok(())
    }
}

impl Outputs {
    /// The probes due now (`all`: every one), to the observer.
    fn probes(
        &mut self,
        sim: &AnySimulation,
        all: bool,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        let Some(probes) = self.probes.as_mut() else {
            return Ok(());
        };
        let t = Instant::now();
        let record = {
            let watching: &dyn Observer = observer;
            let poll = || watching.cancelled();
            probes
                .sample(sim, all, Cancel::new(&poll))
                .map_err(RunError::from_engine)?
        };
        if let Some(record) = record {
            observer.on_probes(&record).map_err(RunError::Output)?;
        }
        self.recording += t.elapsed();
        Ok(())
    }
}

/// A run starting from a checkpoint: its state restored (a branch's with other terms
/// evaluated again).
fn restore(sim: &mut AnySimulation, start: &Start) -> Result<(), RunError> {
    match start {
        Start::Fresh => {}
        Start::Restart(c) => c.restore_into(sim, true).map_err(resume_error)?,
        Start::Branch {
            checkpoint,
            reevaluate,
        } => {
            checkpoint.restore_into(sim, false).map_err(resume_error)?;
            if *reevaluate {
                sim.reevaluate().map_err(resume_error)?;
            }
        }
    }
    Ok(())
}

/// Between two steps: a suspension, a cancel or a spent wall-clock budget stops the run (after
/// a checkpoint, when the run writes them); otherwise a checkpoint is written when due.
fn between_steps(
    checkpoints: &mut Option<Checkpointer<'_>>,
    sim: &mut AnySimulation,
    state: impl FnOnce() -> RunState,
    out_of_time: bool,
    observer: &mut dyn Observer,
) -> Result<(), RunError> {
    let (step, t) = (sim.step_count(), sim.time());
    if observer.suspend_requested() {
        if let Some(c) = checkpoints {
            c.write(sim, state(), Kind::Rolling, observer)?;
            return Err(RunError::Suspended { step, t });
        }
    }
    if observer.cancelled() || observer.cancel_pending() {
        if let Some(c) = checkpoints {
            c.write(sim, state(), Kind::Kept, observer)?;
        }
        return Err(RunError::Cancelled { step });
    }
    if out_of_time {
        if let Some(c) = checkpoints {
            c.write(sim, state(), Kind::Kept, observer)?;
        }
        return Err(RunError::Paused { step, t });
    }
    // The state before the end time shortens the last steps: a run continued past the end
    // goes on from it as a longer run would have. None is written after it: the states of
    // the shortened steps are this run's alone.
    if let Some(c) = checkpoints.as_mut().filter(|c| !c.before_end_written) {
        let due = if sim.next_step_lands_on_end() {
            c.before_end_written = true;
            Some(Kind::Kept)
        } else {
            c.schedule.due(t).map(|due| match due {
                Due::Interval => Kind::Kept,
                Due::Wall => Kind::Rolling,
            })
        };
        if let Some(kind) = due {
            c.write(sim, state(), kind, observer)?;
        }
    }
    Ok(())
}

fn resume_error(e: EngineError) -> RunError {
    RunError::Resume(e.to_string())
}

/// Writes the checkpoints of one run.
struct Checkpointer<'a> {
    settings: Checkpointing<'a>,
    schedule: CheckpointSchedule,
    /// Whether the state before the shortened last steps is written.
    before_end_written: bool,
}

impl Checkpointer<'_> {
    /// Has the observer make its output durable up to this step (the recording a resumed run
    /// continues), then writes the checkpoint and tells the observer.
    fn write(
        &mut self,
        sim: &mut AnySimulation,
        state: RunState,
        kind: Kind,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        observer.before_checkpoint().map_err(RunError::Output)?;
        let checkpoint = Checkpoint::capture(sim, state.to_image(), self.settings.case_json)
            .map_err(RunError::from_engine)?;
        let written = self
            .settings
            .dir
            .save(&checkpoint, kind)
            .map_err(RunError::Checkpoint)?;
        self.schedule.written(sim.time());
        observer.on_checkpoint(&written, sim.time());
        Ok(())
    }
}

/// A frame with densities and pressures at the frame's own positions (the integrator keeps
/// half-step values), computed without changing the run; cancelled like a step.
fn output_frame<'s>(
    sim: &'s AnySimulation,
    observer: &dyn Observer,
) -> Result<Frame<'s>, RunError> {
    let poll = || observer.cancelled();
    sim.refreshed_frame_cancellable(Cancel::new(&poll))
        .map_err(RunError::from_engine)
}
