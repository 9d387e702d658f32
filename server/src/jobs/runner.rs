//! The driver of one job: its own std thread, which runs [`sph_runner::run_job`] inside the
//! shared rayon pool and feeds the job's info, `status.json` and hub from the observer.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, JobStatus, StatusRecord, StreamMessage};
use sph_runner::{run_job, JobSpec, Observer, ObserverError};

use super::queue::Pending;
use super::{Job, Manager, Store};
use crate::stream::Hub;

/// The recording's size is checked at every frame and at least every this many steps.
const SIZE_CHECK_STEPS: u64 = 1000;

/// How long a cancel waits for the step to end (and a final checkpoint) before it stops the
/// step itself.
const CANCEL_AT_STEP_END: std::time::Duration = std::time::Duration::from_millis(250);

/// The error of a job stopped because the server shut down.
pub const SHUT_DOWN: &str = "interrupted: the server shut down";

/// Starts the job's driver thread; the job's run slot is released when it ends.
pub(super) fn spawn(manager: Arc<Manager>, pending: Pending) {
    let name = format!("job-{}", pending.job.id);
    let job = Arc::clone(&pending.job);
    let thread_manager = Arc::clone(&manager);
    let started = std::thread::Builder::new().name(name).spawn(move || {
        drive(&thread_manager, pending);
        thread_manager.job_ended();
    });
    if let Err(e) = started {
        tracing::error!(job = job.id, error = %e, "cannot start a job thread");
        let status = failed(0, 0.0, "the server could not start the job".into());
        let mut observer = JobObserver::new(&manager, &job);
        let _ = observer.on_status(&status);
        job.drop_hub_of(observer.hub.as_ref());
        if let Some(forward) = job.forward() {
            forward.ended(&job.info());
        }
        manager.job_ended();
    }
}

fn drive(manager: &Manager, pending: Pending) {
    let Pending {
        job,
        case,
        case_json,
        start,
    } = pending;
    let span = tracing::info_span!("job", id = job.id);
    let _entered = span.enter();
    tracing::info!(particles = case.particle_count(), "job started");
    let recording = manager.store.recording(&job.id);
    let mut observer = JobObserver::new(manager, &job);
    let checkpoints = manager
        .store
        .checkpoints(&job.id, manager.settings.checkpoint_keep);
    let spec = JobSpec {
        stop_after_steps: None,
        start,
        checkpoints: Some((&checkpoints, Some(manager.settings.checkpoint_every))),
        case: &case,
        case_json: &case_json,
        recording: Some(&recording),
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        manager.pool.install(|| {
            // One job at a time on the pool: keep its threads awake between a step's passes.
            let _warm = (manager.settings.max_jobs == 1).then(sph_runner::WarmPool::start);
            run_job(spec, &mut observer)
        })
    }));
    match outcome {
        Ok(outcome) if outcome.status.status == JobStatus::Running => {
            // Suspended by the shutdown after a checkpoint: still running on disk, resumed at
            // the next start.
            job.progress(outcome.status.step, outcome.status.t);
            if let Err(e) = manager.store.write_status(&job.info()) {
                tracing::error!(error = format!("{e:#}"), "cannot write the job status");
            }
            tracing::info!(step = outcome.status.step, "job suspended at a checkpoint");
        }
        Ok(outcome) => tracing::info!(
            status = outcome.status.status.as_str(),
            step = outcome.status.step,
            error = outcome.status.error,
            "job ended"
        ),
        Err(_) => {
            tracing::error!("the job panicked");
            let info = job.info();
            let reason = "internal error".to_string();
            let partial = manager.store.partial(&job.id);
            if partial.exists() {
                if let Err(e) = crate::recorded::recover(&partial, &reason) {
                    tracing::warn!(error = format!("{e:#}"), "partial recording not recovered");
                }
            }
            let _ = observer.on_status(&failed(info.step, info.t, reason));
        }
    }
    job.drop_hub_of(observer.hub.as_ref());
    if let Some(forward) = job.forward() {
        forward.ended(&job.info());
    }
}

fn failed(step: u64, t: f64, error: String) -> StatusRecord {
    StatusRecord {
        status: JobStatus::Failed,
        step,
        t,
        error: Some(error),
    }
}

/// Feeds a job's progress to its info, its `status.json` and its watchers.
struct JobObserver {
    job: Arc<Job>,
    hub: Option<Arc<Hub>>,
    store: Store,
    partial: PathBuf,
    stopping: Arc<AtomicBool>,
    max_recording_bytes: u64,
    next_size_check: u64,
}

impl JobObserver {
    fn new(manager: &Manager, job: &Arc<Job>) -> JobObserver {
        JobObserver {
            job: Arc::clone(job),
            hub: job.hub(),
            store: manager.store.clone(),
            partial: manager.store.partial(&job.id),
            stopping: Arc::clone(&manager.stopping),
            max_recording_bytes: manager.settings.max_recording_bytes,
            next_size_check: SIZE_CHECK_STEPS,
        }
    }

    fn publish(&self, message: StreamMessage) {
        if let Some(forward) = self.job.forward() {
            forward.message(&message);
        }
        if let Some(hub) = &self.hub {
            hub.publish(&message);
        }
    }

    /// Stops the run once the recording on disk is larger than allowed.
    fn check_recording_size(&self) -> Result<(), ObserverError> {
        let size = std::fs::metadata(&self.partial).map_or(0, |m| m.len());
        if size > self.max_recording_bytes {
            return Err(format!(
                "the recording exceeds the server's limit of {} bytes",
                self.max_recording_bytes
            )
            .into());
        }
        Ok(())
    }
}

impl Observer for JobObserver {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.job.progress(d.step, d.t);
        self.publish(StreamMessage::Diagnostics(*d));
        if d.step >= self.next_size_check {
            self.next_size_check = d.step + SIZE_CHECK_STEPS;
            self.check_recording_size()?;
        }
        Ok(())
    }

    /// The recorder has the probes already; watchers hear of them as a `probes` message.
    fn on_probes(&mut self, p: &sph_proto::ProbesRecord) -> Result<(), ObserverError> {
        self.publish(StreamMessage::Probes(p.clone()));
        Ok(())
    }

    /// The recorder has the frame already; the hub keeps it as the newest (a copy, one frame).
    fn on_frame(&mut self, frame: &Frame) -> Result<(), ObserverError> {
        if let Some(hub) = &self.hub {
            hub.publish_frame(frame.to_owned_frame());
        }
        self.check_recording_size()
    }

    /// The info and `status.json` are updated before watchers hear of the change, so that a
    /// watcher who sees the terminal status and asks for the job sees it finished.
    fn on_status(&mut self, s: &StatusRecord) -> Result<(), ObserverError> {
        if s.status.is_terminal() {
            self.recover_unfinished_recording(s);
        }
        if s.status == JobStatus::Running {
            self.preload_recorded_frames();
        }
        let info = self.job.apply(s);
        if let Err(e) = self.store.write_status(&info) {
            tracing::error!(error = format!("{e:#}"), "cannot write the job status");
        }
        self.publish(StreamMessage::Status(s.clone()));
        Ok(())
    }

    /// A user's cancel, inside a step once it has waited [`CANCEL_AT_STEP_END`] for the step
    /// to end (a long step is cut short; the job then continues from its last checkpoint).
    fn cancelled(&self) -> bool {
        self.job.cancel_requested_for(CANCEL_AT_STEP_END)
    }

    /// A user's cancel, at the next step boundary, after a final checkpoint.
    fn cancel_pending(&self) -> bool {
        self.job.cancel_requested()
    }

    /// The server shutting down: the job stops at its next step after a checkpoint, to resume
    /// at the next start.
    fn suspend_requested(&self) -> bool {
        self.stopping.load(Ordering::Relaxed)
    }

    fn on_checkpoint(&mut self, written: &sph_runner::checkpoint::Written, t: f64) {
        let info = self.job.checkpointed(sph_proto::CheckpointInfo {
            step: written.step,
            t,
            bytes: written.bytes,
        });
        if let Err(e) = self.store.write_status(&info) {
            tracing::error!(error = format!("{e:#}"), "cannot write the job status");
        }
        if let Some(forward) = self.job.forward() {
            forward.checkpoint(written, t);
        }
    }

    /// A stop that is not the user's cancel is the server's shutdown.
    fn stop_reason(&self) -> Option<String> {
        (!self.job.cancel_requested() && self.stopping.load(Ordering::Relaxed))
            .then(|| SHUT_DOWN.to_string())
    }
}

impl JobObserver {
    /// The run starts: the frames its recording already holds (a continued recording's, copied
    /// up to the checkpoint; none for a fresh one) come before its own in the hub's count.
    fn preload_recorded_frames(&self) {
        let Some(hub) = &self.hub else { return };
        if !self.partial.exists() {
            return;
        }
        let source = crate::frames::Source {
            path: self.partial.clone(),
            lenient: true,
        };
        match crate::frames::list(&source, crate::frames::FrameKind::Fluid) {
            Ok(records) => hub.preload_frames(records),
            Err(e) => tracing::warn!(error = %e, "the recording's earlier frames are not counted"),
        }
    }

    /// A recording the runner could not finish (its writes failed) is recovered into a
    /// readable file before anyone hears the job ended; on a full disk that fails too, and the
    /// `.partial` stays (served as it is, recovered at the next start, freed by DELETE).
    fn recover_unfinished_recording(&self, end: &StatusRecord) {
        let recording = self.store.recording(&self.job.id);
        if !self.partial.exists() || recording.exists() {
            return;
        }
        let reason = end.error.as_deref().unwrap_or("failed");
        if let Err(e) = crate::recorded::recover(&self.partial, reason) {
            tracing::warn!(
                error = format!("{e:#}"),
                "unfinished recording kept as .partial"
            );
        }
    }
}
