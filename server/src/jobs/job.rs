//! One job as the server holds it: its public info, its cancellation flag and, while it is
//! queued or running, the hub its watchers subscribe to.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

use sph_proto::{JobInfo, JobStatus, StatusRecord};

use super::Forward;
use crate::ids::now_rfc3339;
use crate::stream::Hub;

#[derive(Debug)]
pub struct Job {
    pub id: String,
    info: Mutex<JobInfo>,
    cancel: AtomicBool,
    /// When the cancel was asked for.
    cancel_at: Mutex<Option<Instant>>,
    hub: Mutex<Option<Arc<Hub>>>,
    /// A cluster node's mirror of the run ([`Forward`]); none on a standalone server.
    forward: Option<Arc<dyn Forward>>,
}

impl Job {
    pub fn new(info: JobInfo, hub: Option<Arc<Hub>>) -> Job {
        Job {
            id: info.id.clone(),
            info: Mutex::new(info),
            cancel: AtomicBool::new(false),
            cancel_at: Mutex::new(None),
            hub: Mutex::new(hub),
            forward: None,
        }
    }

    /// The job with `forward` told of its run.
    pub fn forwarded_to(mut self, forward: Arc<dyn Forward>) -> Job {
        self.forward = Some(forward);
        self
    }

    pub fn forward(&self) -> Option<&Arc<dyn Forward>> {
        self.forward.as_ref()
    }

    /// A snapshot of the job's info.
    pub fn info(&self) -> JobInfo {
        lock(&self.info).clone()
    }

    pub fn status(&self) -> JobStatus {
        lock(&self.info).status
    }

    /// The live hub, while the job has one (queued or running, or just finished).
    pub fn hub(&self) -> Option<Arc<Hub>> {
        lock(&self.hub).clone()
    }

    /// Forgets the hub once the job is finished: later watchers read the recording.
    pub fn drop_hub(&self) {
        lock(&self.hub).take();
    }

    /// Forgets `hub`, the one a run fed, once that run is over; a newer one stays (the job
    /// was continued between the run's terminal status and the end of its thread).
    pub fn drop_hub_of(&self, ran_with: Option<&Arc<Hub>>) {
        let mut hub = lock(&self.hub);
        if hub
            .as_ref()
            .zip(ran_with)
            .is_some_and(|(h, r)| Arc::ptr_eq(h, r))
        {
            hub.take();
        }
    }

    /// Asks the running job to stop at its next step.
    pub fn request_cancel(&self) {
        lock(&self.cancel_at).get_or_insert_with(Instant::now);
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether a cancel was asked for at least `wait` ago (an atomic load while none was).
    pub fn cancel_requested_for(&self, wait: std::time::Duration) -> bool {
        self.cancel_requested() && lock(&self.cancel_at).is_some_and(|at| at.elapsed() >= wait)
    }

    pub fn cancel_requested(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Records the step the job has reached.
    pub fn progress(&self, step: u64, t: f64) {
        let mut info = lock(&self.info);
        info.step = step;
        info.t = t;
    }

    /// A finished job queued again (continued): its new info and hub, the cancel flag lowered.
    pub fn restart(&self, info: JobInfo, hub: Arc<Hub>) {
        *lock(&self.info) = info;
        self.cancel.store(false, Ordering::Relaxed);
        *lock(&self.cancel_at) = None;
        *lock(&self.hub) = Some(hub);
    }

    /// Records the job's newest checkpoint and returns the updated info.
    pub fn checkpointed(&self, checkpoint: sph_proto::CheckpointInfo) -> JobInfo {
        let mut info = lock(&self.info);
        info.checkpoint = Some(checkpoint);
        info.clone()
    }

    /// Applies a status change and returns the updated info.
    pub fn apply(&self, s: &StatusRecord) -> JobInfo {
        let mut info = lock(&self.info);
        apply_status(&mut info, s);
        info.clone()
    }
}

/// `info` after the status change `s`: status, step, time, error and timestamps.
pub fn apply_status(info: &mut JobInfo, s: &StatusRecord) {
    info.status = s.status;
    info.step = s.step;
    info.t = s.t;
    info.error.clone_from(&s.error);
    if s.status == JobStatus::Running && info.started.is_none() {
        info.started = Some(now_rfc3339());
    }
    if s.status.is_terminal() {
        info.finished = Some(now_rfc3339());
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // Every update is a plain assignment: the data stays consistent after a panic elsewhere.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_drops_its_own_hub_and_not_a_continuations() {
        let info: JobInfo = serde_json::from_value(serde_json::json!({
            "id": "01ARZ3NDEKTSV4RRFFQ69G5FAV", "name": "q", "status": "running", "step": 0,
            "t": 0.0, "t_end": 1.0, "particles": 1, "created": ""
        }))
        .unwrap();
        let first = Arc::new(Hub::new(4));
        let job = Job::new(info.clone(), Some(Arc::clone(&first)));
        let second = Arc::new(Hub::new(4));
        // Continued after the first run's terminal status, before its thread ended.
        job.restart(info, Arc::clone(&second));
        job.drop_hub_of(Some(&first));
        assert!(job.hub().is_some_and(|h| Arc::ptr_eq(&h, &second)));
        job.drop_hub_of(None);
        assert!(job.hub().is_some());
        job.drop_hub_of(Some(&second));
        assert!(job.hub().is_none());
    }
}
