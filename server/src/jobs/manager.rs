//! The `Manager`: every job of this server, the queue that starts them, and the operations
//! the REST handlers call (all synchronous; handlers run them on tokio's blocking threads).

use std::collections::BTreeMap;
use std::ops::Bound;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, RwLock};
use std::time::{Duration, Instant};

use sph_proto::{parse_case, JobInfo, JobList, JobStatus, Limits, StatusRecord, StreamMessage};

use super::queue::{Pending, Queue, QueueFull};
use super::{runner, Job, Store};
use sph_runner::recorder::is_storage_full;

use crate::error::ApiError;
use crate::ids::{new_id, now_rfc3339};
use crate::stream::Hub;

/// What the manager needs from the configuration.
#[derive(Debug, Clone)]
pub struct Settings {
    pub limits: Limits,
    pub max_jobs: usize,
    pub max_queue: usize,
    pub max_recording_bytes: u64,
    pub stream_buffer: usize,
    pub stream_tail: usize,
    /// Submissions are refused (507) while the data directory has less free space than this.
    pub min_free_bytes: u64,
    /// Wall time between a running job's rolling checkpoints.
    pub checkpoint_every: Duration,
    /// Rolling checkpoints kept per job.
    pub checkpoint_keep: usize,
}

#[derive(Debug)]
pub struct Manager {
    jobs: RwLock<BTreeMap<String, Arc<Job>>>,
    queue: Mutex<Queue>,
    /// Signalled (with the queue's lock) whenever a running job ends.
    job_ended: Condvar,
    /// Set once the server shuts down: no job starts, running ones stop at their next step.
    pub(super) stopping: Arc<AtomicBool>,
    pub(super) store: Store,
    pub(super) pool: rayon::ThreadPool,
    pub(super) settings: Settings,
}

impl Manager {
    /// Loads every job of `store` (resuming those that were running from their newest usable
    /// checkpoint, failing those that have none, queuing again, in their original order, those
    /// that were waiting); [`Manager::start`] starts them.
    pub fn open(store: Store, pool: rayon::ThreadPool, settings: Settings) -> anyhow::Result<Self> {
        let mut queue = Queue::new(settings.max_jobs, settings.max_queue);
        let mut jobs = BTreeMap::new();
        // Jobs that were running resume first, then those that were waiting, each by id (in
        // creation order).
        let mut resumed = Vec::new();
        for loaded in store.load_all(crate::recorded::recover)? {
            let mut info = loaded.info;
            if let Some(checkpoint) = loaded.resume {
                match requeue(&store, &info, &settings) {
                    Ok((case, case_json)) => {
                        info.resumed.push(sph_proto::Resumed {
                            from_step: checkpoint.step(),
                            at: crate::ids::now_rfc3339(),
                            why: "restart".into(),
                        });
                        info.step = checkpoint.step();
                        info.t = checkpoint.time();
                        if let Err(e) = store.write_status(&info) {
                            tracing::warn!(error = format!("{e:#}"), "status not written");
                        }
                        let hub =
                            Arc::new(Hub::with_tail(settings.stream_buffer, settings.stream_tail));
                        hub.publish(&StreamMessage::Status(StatusRecord {
                            status: JobStatus::Running,
                            step: checkpoint.step(),
                            t: checkpoint.time(),
                            error: None,
                        }));
                        let job = Arc::new(Job::new(info.clone(), Some(Arc::clone(&hub))));
                        tracing::info!(job = info.id, from_step = checkpoint.step(), "resumed");
                        resumed.push(Pending {
                            job: Arc::clone(&job),
                            case,
                            case_json,
                            start: sph_runner::Start::Restart(Box::new(checkpoint)),
                        });
                        jobs.insert(info.id.clone(), job);
                        continue;
                    }
                    Err(why) => {
                        tracing::warn!(job = info.id, error = why, "running job not resumed");
                        let failed = StatusRecord {
                            status: JobStatus::Failed,
                            step: info.step,
                            t: info.t,
                            error: Some(why),
                        };
                        super::job::apply_status(&mut info, &failed);
                        let _ = store.write_status(&info);
                    }
                }
            }
            if info.status == JobStatus::Queued {
                match requeue(&store, &info, &settings) {
                    Ok((case, case_json)) => {
                        let queued = Arc::new(Hub::new(settings.stream_buffer));
                        queued.publish(&StreamMessage::Status(queued_status()));
                        let job = Arc::new(Job::new(info.clone(), Some(Arc::clone(&queued))));
                        tracing::info!(job = info.id, "queued again");
                        queue.requeue(Pending {
                            job: Arc::clone(&job),
                            case,
                            case_json,
                            start: sph_runner::Start::Fresh,
                        });
                        jobs.insert(info.id.clone(), job);
                        continue;
                    }
                    Err(why) => {
                        tracing::warn!(job = info.id, error = why, "queued job not run");
                        super::job::apply_status(
                            &mut info,
                            &StatusRecord {
                                status: JobStatus::Failed,
                                step: 0,
                                t: 0.0,
                                error: Some(why),
                            },
                        );
                        if let Err(e) = store.write_status(&info) {
                            tracing::warn!(error = format!("{e:#}"), "status not written");
                        }
                    }
                }
            }
            jobs.insert(info.id.clone(), Arc::new(Job::new(info, None)));
        }
        queue.resume_first(resumed);
        Ok(Manager {
            jobs: RwLock::new(jobs),
            queue: Mutex::new(queue),
            job_ended: Condvar::new(),
            stopping: Arc::new(AtomicBool::new(false)),
            store,
            pool,
            settings,
        })
    }

    /// Starts the jobs queued at start-up while run slots are free.
    pub fn start(self: &Arc<Self>) {
        self.dispatch();
    }

    /// The server is shutting down: submissions are refused, no queued job starts (they stay
    /// queued on disk for the next start), and each running job stops at its next step after a
    /// checkpoint, to resume first at the next start.
    pub fn shut_down(&self) {
        self.stopping.store(true, Ordering::Relaxed);
        let (running, queued) = self.load();
        tracing::info!(running, queued, "stopping the jobs");
    }

    /// Waits until no job runs, at most `timeout`; whether none does.
    pub fn wait_idle(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        let mut queue = self.lock_queue();
        while queue.running() > 0 {
            let now = Instant::now();
            if now >= deadline {
                return false;
            }
            queue = self
                .job_ended
                .wait_timeout(queue, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        true
    }

    pub fn store(&self) -> &Store {
        &self.store
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Validates `case_json`, stores the job and queues it.
    pub fn submit(self: &Arc<Self>, case_json: String) -> Result<JobInfo, ApiError> {
        if self.stopping.load(Ordering::Relaxed) {
            return Err(ApiError::ShuttingDown);
        }
        let case = parse_case(&case_json, &self.settings.limits)?;
        let start = match &case.initial_state {
            Some(from) => self.branch_start(&case_json, from)?,
            None => sph_runner::Start::Fresh,
        };
        self.check_free_space()?;
        let info = queued_info(new_id(), &case);
        let hub = Arc::new(Hub::with_tail(
            self.settings.stream_buffer,
            self.settings.stream_tail,
        ));
        hub.publish(&StreamMessage::Status(queued_status()));
        let job = Arc::new(Job::new(info.clone(), Some(hub)));
        {
            // Under the queue lock, so that a full queue refuses before anything is stored.
            let mut queue = self.lock_queue();
            queue
                .check_room()
                .map_err(|QueueFull(n)| ApiError::QueueFull(n))?;
            self.store.create(&info, &case_json).map_err(|e| {
                if is_storage_full(e.as_ref()) {
                    ApiError::InsufficientStorage(
                        "no space left on device for the job's files".into(),
                    )
                } else {
                    ApiError::Internal(e)
                }
            })?;
            self.write_jobs().insert(info.id.clone(), Arc::clone(&job));
            queue
                .push(Pending {
                    job,
                    case,
                    case_json,
                    start,
                })
                .map_err(|QueueFull(n)| ApiError::QueueFull(n))?;
        }
        tracing::info!(job = info.id, name = info.name, "job queued");
        self.dispatch();
        Ok(info)
    }

    pub fn get(&self, id: &str) -> Result<Arc<Job>, ApiError> {
        self.read_jobs()
            .get(id)
            .cloned()
            .ok_or_else(|| ApiError::NoSuchJob(id.into()))
    }

    /// Up to `limit` jobs, newest first, older than `cursor` (an id) if given.
    pub fn list(&self, limit: usize, cursor: Option<&str>) -> JobList {
        let jobs = self.read_jobs();
        let end = cursor.map_or(Bound::Unbounded, Bound::Excluded);
        let older = jobs.range::<str, _>((Bound::Unbounded, end));
        let mut page: Vec<JobInfo> = older.rev().take(limit + 1).map(|(_, j)| j.info()).collect();
        let next_cursor = if page.len() > limit {
            page.truncate(limit);
            page.last().map(|j| j.id.clone())
        } else {
            None
        };
        JobList {
            jobs: page,
            next_cursor,
        }
    }

    /// Cancels a job: a queued one at once, a running one at its next step (the answer then
    /// still shows it running). 409 when it has already finished.
    pub fn cancel(&self, id: &str) -> Result<JobInfo, ApiError> {
        let job = self.get(id)?;
        let waiting = self.lock_queue().remove(id);
        if let Some(pending) = waiting {
            let status = StatusRecord {
                status: JobStatus::Cancelled,
                step: 0,
                t: 0.0,
                error: Some("cancelled while queued".into()),
            };
            let info = pending.job.apply(&status);
            if let Some(hub) = pending.job.hub() {
                hub.publish(&StreamMessage::Status(status));
            }
            pending.job.drop_hub();
            self.store.write_status(&info).map_err(ApiError::Internal)?;
            tracing::info!(job = id, "queued job cancelled");
            return Ok(info);
        }
        let info = job.info();
        if info.status.is_terminal() {
            return Err(ApiError::Conflict(format!(
                "job {id} has already finished ({})",
                info.status.as_str()
            )));
        }
        job.request_cancel();
        tracing::info!(job = id, "cancellation requested");
        Ok(job.info())
    }

    /// Removes a finished job and its files; 409 while it is queued or running.
    pub fn delete(&self, id: &str) -> Result<(), ApiError> {
        let job = self.get(id)?;
        let status = job.status();
        if !status.is_terminal() {
            return Err(ApiError::Conflict(format!(
                "job {id} is {}: cancel it first",
                status.as_str()
            )));
        }
        self.write_jobs().remove(id);
        self.store.remove(id).map_err(ApiError::Internal)?;
        tracing::info!(job = id, "job deleted");
        Ok(())
    }

    /// 507 while the data directory has less free space than the margin.
    fn check_free_space(&self) -> Result<(), ApiError> {
        let margin = self.settings.min_free_bytes;
        match self.store.free_bytes() {
            Ok(free) if free < margin => Err(ApiError::InsufficientStorage(format!(
                "the data directory has {free} bytes free, less than the server's margin of \
                 {margin} bytes (--min-free-bytes): delete finished jobs to make room"
            ))),
            Ok(_) => Ok(()),
            Err(e) => {
                // Not knowing is no reason to refuse: a full disk still fails cleanly.
                tracing::warn!(error = %e, "free space unknown");
                Ok(())
            }
        }
    }

    /// Runs a job a cluster node has claimed (its files already in the store): it starts at
    /// once when a slot is free, the node claiming only then.
    pub fn adopt(self: &Arc<Self>, pending: Pending) {
        let id = pending.job.id.clone();
        self.write_jobs().insert(id, Arc::clone(&pending.job));
        self.lock_queue().requeue(pending);
        self.dispatch();
    }

    /// A job known here no more (a cluster's job deleted, or lost to another node): its entry
    /// and files go, a queued one leaves the queue.
    pub fn forget(&self, id: &str) {
        self.lock_queue().remove(id);
        self.write_jobs().remove(id);
        if let Err(e) = self.store.remove(id) {
            tracing::warn!(job = id, error = format!("{e:#}"), "job files not removed");
        }
    }

    /// The jobs that are queued or running here.
    pub fn active(&self) -> Vec<Arc<Job>> {
        self.read_jobs()
            .values()
            .filter(|j| !j.status().is_terminal())
            .cloned()
            .collect()
    }

    /// A finished job read from elsewhere (a cluster's), for the reads of its files.
    pub fn insert_finished(&self, info: JobInfo) -> Arc<Job> {
        let job = Arc::new(Job::new(info, None));
        self.write_jobs()
            .entry(job.id.clone())
            .or_insert(job)
            .clone()
    }

    /// `(running, waiting)` job counts.
    pub fn load(&self) -> (usize, usize) {
        let queue = self.lock_queue();
        (queue.running(), queue.waiting())
    }

    /// Starts waiting jobs while run slots are free.
    pub(super) fn dispatch(self: &Arc<Self>) {
        loop {
            if self.stopping.load(Ordering::Relaxed) {
                return;
            }
            let next = self.lock_queue().start_next();
            match next {
                Some(pending) => runner::spawn(Arc::clone(self), pending),
                None => return,
            }
        }
    }

    /// Called by a driver thread when its job has ended.
    pub(super) fn job_ended(self: &Arc<Self>) {
        self.lock_queue().finished();
        self.job_ended.notify_all();
        self.dispatch();
    }

    pub(super) fn lock_queue(&self) -> MutexGuard<'_, Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn read_jobs(&self) -> std::sync::RwLockReadGuard<'_, BTreeMap<String, Arc<Job>>> {
        self.jobs.read().unwrap_or_else(|p| p.into_inner())
    }

    fn write_jobs(&self) -> std::sync::RwLockWriteGuard<'_, BTreeMap<String, Arc<Job>>> {
        self.jobs.write().unwrap_or_else(|p| p.into_inner())
    }
}

/// A new job's info: queued, at step 0.
pub fn queued_info(id: String, case: &sph_proto::Case) -> JobInfo {
    JobInfo {
        id,
        name: case.name.clone(),
        status: JobStatus::Queued,
        step: 0,
        t: 0.0,
        t_end: case.time.end,
        particles: case.particle_count(),
        created: now_rfc3339(),
        started: None,
        finished: None,
        error: None,
        resumed: Vec::new(),
        checkpoint: None,
    }
}

/// The first message of a queued job's stream.
pub fn queued_status() -> StatusRecord {
    StatusRecord {
        status: JobStatus::Queued,
        step: 0,
        t: 0.0,
        error: None,
    }
}

/// The case of a job found queued at start-up, validated again (the limits may have changed);
/// the reason it cannot run otherwise.
fn requeue(
    store: &Store,
    info: &JobInfo,
    settings: &Settings,
) -> Result<(sph_proto::Case, String), String> {
    let path = store.case(&info.id);
    let case_json = std::fs::read_to_string(&path).map_err(|e| {
        format!(
            "not run after a restart: cannot read {}: {e}",
            path.display()
        )
    })?;
    let case = parse_case(&case_json, &settings.limits)
        .map_err(|e| format!("not run after a restart: {e}"))?;
    Ok((case, case_json))
}
