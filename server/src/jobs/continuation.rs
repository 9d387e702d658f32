//! Runs that start from a checkpoint: a finished job continued as the same job, and a branch's
//! start from another job's state (docs/checkpoints.md).

use std::sync::atomic::Ordering;
use std::sync::Arc;

use sph_proto::{parse_case, JobInfo, JobStatus, StreamMessage};

use super::manager::queued_status;
use super::queue::{Pending, QueueFull};
use super::Manager;
use crate::error::ApiError;
use crate::ids::now_rfc3339;
use crate::stream::Hub;

impl Manager {
    /// Where a branch (`initial_state`) starts: the source job's checkpoint nearest the time
    /// asked for; 422 naming `/initial_state/...` when the source is unknown, has no checkpoint,
    /// or holds other particles.
    pub(super) fn branch_start(
        &self,
        case_json: &str,
        from: &sph_proto::InitialStateSpec,
    ) -> Result<sph_runner::Start, ApiError> {
        let invalid = |pointer: &str, detail: String| {
            ApiError::InvalidCase(vec![sph_proto::FieldError {
                pointer: pointer.into(),
                detail,
            }])
        };
        if self.get(&from.job).is_err() {
            return Err(invalid(
                "/initial_state/job",
                format!("no job {}", from.job),
            ));
        }
        let dir = self
            .store
            .checkpoints(&from.job, self.settings.checkpoint_keep);
        // Chosen by their headers; only the chosen one is read whole (and checked).
        let nearest = dir
            .list()
            .into_iter()
            .filter_map(|(_, _, path)| {
                let t = sph_runner::checkpoint::Checkpoint::read_header(&path)
                    .ok()?
                    .t;
                Some((t, path))
            })
            .min_by(|a, b| (a.0 - from.time).abs().total_cmp(&(b.0 - from.time).abs()))
            .map(|(_, path)| sph_runner::checkpoint::Checkpoint::read(&path))
            .transpose()
            .map_err(|e| {
                invalid(
                    "/initial_state/job",
                    format!(
                        "the checkpoint nearest t = {} cannot be read: {e}",
                        from.time
                    ),
                )
            })?
            .ok_or_else(|| {
                invalid(
                    "/initial_state/job",
                    format!("job {} has no checkpoint to start from", from.job),
                )
            })?;
        tracing::info!(
            from = from.job,
            step = nearest.step(),
            t = nearest.time(),
            "branch"
        );
        sph_runner::branch_from(case_json, nearest).map_err(|e| {
            let (pointer, detail) = e.split_once(": ").unwrap_or(("/initial_state", &e));
            invalid(pointer, detail.to_string())
        })
    }

    /// Runs a finished job on from its newest checkpoint, as the same job: to `end` (later than
    /// its own) or, for a paused or cancelled job, to its own end. 409 unless it succeeded, was
    /// cancelled or paused and has a checkpoint; 422 naming `/end` for an end it has passed.
    pub fn continue_job(self: &Arc<Self>, id: &str, end: Option<f64>) -> Result<JobInfo, ApiError> {
        if self.stopping.load(Ordering::Relaxed) {
            return Err(ApiError::ShuttingDown);
        }
        let job = self.get(id)?;
        let info = job.info();
        if !matches!(
            info.status,
            JobStatus::Succeeded | JobStatus::Cancelled | JobStatus::Paused
        ) {
            return Err(ApiError::Conflict(format!(
                "job {id} is {}: only a succeeded, cancelled or paused job can be continued",
                info.status.as_str()
            )));
        }
        let end_error = |detail: String| {
            ApiError::InvalidCase(vec![sph_proto::FieldError {
                pointer: "/end".into(),
                detail,
            }])
        };
        let end = match end {
            Some(e)
                if !(e.is_finite() && e > info.t_end) && info.status == JobStatus::Succeeded =>
            {
                return Err(end_error(format!(
                    "must be later than the job's end {}, got {e}",
                    info.t_end
                )))
            }
            Some(e) if !(e.is_finite() && e > info.t) => {
                return Err(end_error(format!(
                    "must be later than the job's time {}, got {e}",
                    info.t
                )))
            }
            Some(e) => e,
            None if info.status == JobStatus::Succeeded => {
                return Err(end_error("a succeeded job needs a later end".into()))
            }
            None => info.t_end,
        };
        let (checkpoint, _) = self
            .store
            .checkpoints(id, self.settings.checkpoint_keep)
            .newest_valid(None);
        let checkpoint = checkpoint.ok_or_else(|| {
            ApiError::Conflict(format!("job {id} has no checkpoint to continue from"))
        })?;
        // The same job: its frame schedule and everything but the end stay.
        let old_json = std::fs::read_to_string(self.store.case(id))
            .map_err(|e| ApiError::Internal(e.into()))?;
        let old = parse_case(&old_json, &self.settings.limits)?;
        let mut spec: serde_json::Value =
            serde_json::from_str(&old_json).map_err(|e| ApiError::Internal(e.into()))?;
        spec["time"]["end"] = serde_json::json!(end);
        spec["output"]["frame_interval"] = serde_json::json!(old.output.frame_interval);
        let case_json = spec.to_string();
        let case = parse_case(&case_json, &self.settings.limits)?;
        self.store
            .write_case(id, &case_json)
            .map_err(ApiError::Internal)?;
        let mut info = info;
        info.status = JobStatus::Queued;
        info.t_end = end;
        info.finished = None;
        info.error = None;
        info.resumed.push(sph_proto::Resumed {
            from_step: checkpoint.step(),
            at: now_rfc3339(),
            why: "continue".into(),
        });
        let hub = Arc::new(Hub::with_tail(
            self.settings.stream_buffer,
            self.settings.stream_tail,
        ));
        hub.publish(&StreamMessage::Status(queued_status()));
        let mut queue = self.lock_queue();
        queue
            .check_room()
            .map_err(|QueueFull(n)| ApiError::QueueFull(n))?;
        job.restart(info.clone(), hub);
        self.store.write_status(&info).map_err(ApiError::Internal)?;
        queue
            .push(Pending {
                job,
                case,
                case_json,
                start: sph_runner::Start::Restart(Box::new(checkpoint)),
            })
            .map_err(|QueueFull(n)| ApiError::QueueFull(n))?;
        drop(queue);
        tracing::info!(job = id, end, "continued");
        self.dispatch();
        Ok(info)
    }
}
