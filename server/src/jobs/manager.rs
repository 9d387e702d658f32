//! The `Manager`: every job of this server, the queue that starts them, and the operations
//! the REST handlers call (all synchronous; handlers run them on tokio's blocking threads).

use std::collections::BTreeMap;
use std::ops::Bound;
use std::sync::{Arc, Mutex, MutexGuard, RwLock};

use sph_proto::{parse_case, JobInfo, JobList, JobStatus, Limits, StatusRecord, StreamMessage};

use super::queue::{Pending, Queue, QueueFull};
use super::{runner, Job, Store};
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
}

#[derive(Debug)]
pub struct Manager {
    jobs: RwLock<BTreeMap<String, Arc<Job>>>,
    queue: Mutex<Queue>,
    pub(super) store: Store,
    pub(super) pool: rayon::ThreadPool,
    pub(super) settings: Settings,
}

impl Manager {
    /// Loads every job of `store` (failing those that were interrupted), ready to accept more.
    pub fn open(store: Store, pool: rayon::ThreadPool, settings: Settings) -> anyhow::Result<Self> {
        let jobs = store
            .load_all(crate::recorded::recover)?
            .into_iter()
            .map(|info| (info.id.clone(), Arc::new(Job::new(info, None))))
            .collect();
        Ok(Manager {
            jobs: RwLock::new(jobs),
            queue: Mutex::new(Queue::new(settings.max_jobs, settings.max_queue)),
            store,
            pool,
            settings,
        })
    }

    pub fn store(&self) -> &Store {
        &self.store
    }

    /// Validates `case_json`, stores the job and queues it.
    pub fn submit(self: &Arc<Self>, case_json: String) -> Result<JobInfo, ApiError> {
        let case = parse_case(&case_json, &self.settings.limits)?;
        let info = JobInfo {
            id: new_id(),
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
        };
        let hub = Arc::new(Hub::with_tail(
            self.settings.stream_buffer,
            self.settings.stream_tail,
        ));
        hub.publish(&StreamMessage::Status(StatusRecord {
            status: JobStatus::Queued,
            step: 0,
            t: 0.0,
            error: None,
        }));
        let job = Arc::new(Job::new(info.clone(), Some(hub)));
        {
            // Under the queue lock, so that a full queue refuses before anything is stored.
            let mut queue = self.lock_queue();
            queue
                .check_room()
                .map_err(|QueueFull(n)| ApiError::QueueFull(n))?;
            self.store
                .create(&info, &case_json)
                .map_err(ApiError::Internal)?;
            self.write_jobs().insert(info.id.clone(), Arc::clone(&job));
            queue
                .push(Pending {
                    job,
                    case,
                    case_json,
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

    /// `(running, waiting)` job counts.
    pub fn load(&self) -> (usize, usize) {
        let queue = self.lock_queue();
        (queue.running(), queue.waiting())
    }

    /// Starts waiting jobs while run slots are free.
    fn dispatch(self: &Arc<Self>) {
        loop {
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
        self.dispatch();
    }

    fn lock_queue(&self) -> MutexGuard<'_, Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn read_jobs(&self) -> std::sync::RwLockReadGuard<'_, BTreeMap<String, Arc<Job>>> {
        self.jobs.read().unwrap_or_else(|p| p.into_inner())
    }

    fn write_jobs(&self) -> std::sync::RwLockWriteGuard<'_, BTreeMap<String, Arc<Job>>> {
        self.jobs.write().unwrap_or_else(|p| p.into_inner())
    }
}
