//! The REST operations of a cluster node: what `routes/jobs.rs` calls instead of the local
//! manager's when the server is a node. Every node answers them alike from JetStream.

use std::sync::Arc;

use sph_proto::{parse_case, JobInfo, JobList, JobStatus, StatusRecord, StreamMessage};

use super::mirror::publish_all;
use super::{files, names, Cluster, Owner};
use crate::error::ApiError;
use crate::ids::{is_valid, new_id, now_rfc3339};

/// NATS did not answer: 503, naming the cause.
fn unavailable(e: impl std::fmt::Display) -> ApiError {
    ApiError::Busy(format!("the cluster's NATS server did not answer: {e}"))
}

impl Cluster {
    /// Validates the case, stores it and its record, and queues the job for any node.
    pub async fn submit(self: &Arc<Self>, case_json: String) -> Result<JobInfo, ApiError> {
        if self.is_leaving() {
            return Err(ApiError::ShuttingDown);
        }
        let limits = self.manager.settings().limits;
        let (case, case_json) = tokio::task::spawn_blocking(move || {
            parse_case(&case_json, &limits).map(|case| (case, case_json))
        })
        .await
        .map_err(ApiError::internal)??;
        if case.initial_state.is_some() {
            return Err(ApiError::InvalidCase(vec![sph_proto::FieldError {
                pointer: "/initial_state".into(),
                detail: "a branch from another job's state runs on a standalone server only, \
                         not yet in cluster mode"
                    .into(),
            }]));
        }
        let info = crate::jobs::queued_info(new_id(), &case);
        let id = info.id.clone();
        files::put_bytes(&self.files, &names::case_file(&id), case_json.as_bytes())
            .await
            .map_err(unavailable)?;
        let record: bytes::Bytes = serde_json::to_vec(&info).unwrap_or_default().into();
        self.jobs.create(&id, record).await.map_err(unavailable)?;
        let queued = StreamMessage::Status(crate::jobs::queued_status());
        let events = [
            (
                names::events(&id, "status"),
                format!("{id}.s.queued"),
                serde_json::to_vec(&queued).unwrap_or_default(),
            ),
            (
                names::QUEUE_SUBJECT.to_string(),
                id.clone(),
                id.clone().into_bytes(),
            ),
        ];
        if !publish_all(&self.js, &events).await {
            return Err(unavailable("the job was not queued"));
        }
        tracing::info!(job = id, name = info.name, "job queued in the cluster");
        Ok(info)
    }

    /// A job's record.
    pub async fn info(&self, id: &str) -> Result<JobInfo, ApiError> {
        let value = self.jobs.get(id).await.map_err(unavailable)?;
        value
            .and_then(|v| serde_json::from_slice(&v).ok())
            .ok_or_else(|| ApiError::NoSuchJob(id.into()))
    }

    /// Up to `limit` jobs, newest first, older than `cursor` if given.
    pub async fn list(&self, limit: usize, cursor: Option<&str>) -> Result<JobList, ApiError> {
        let mut ids = names::keys(&self.jobs).await.map_err(unavailable)?;
        ids.retain(|id| is_valid(id) && cursor.is_none_or(|c| id.as_str() < c));
        ids.sort_unstable_by(|a, b| b.cmp(a));
        let mut page = Vec::with_capacity(limit + 1);
        for id in ids {
            if page.len() > limit {
                break;
            }
            if let Ok(info) = self.info(&id).await {
                page.push(info);
            }
        }
        let next_cursor = if page.len() > limit {
            page.truncate(limit);
            page.last().map(|j| j.id.clone())
        } else {
            None
        };
        Ok(JobList {
            jobs: page,
            next_cursor,
        })
    }

    /// A queued job is cancelled at once (by compare-and-set on its record, against a node
    /// claiming it); a running one on its node, which hears of it within milliseconds.
    pub async fn cancel(&self, id: &str) -> Result<JobInfo, ApiError> {
        let entry = self
            .jobs
            .entry(id)
            .await
            .map_err(unavailable)?
            .filter(|e| e.operation == async_nats::jetstream::kv::Operation::Put)
            .ok_or_else(|| ApiError::NoSuchJob(id.into()))?;
        let mut info: JobInfo = serde_json::from_slice(&entry.value)
            .map_err(|e| ApiError::internal(anyhow::anyhow!("the job's record: {e}")))?;
        if info.status.is_terminal() {
            return Err(ApiError::Conflict(format!(
                "job {id} has already finished ({})",
                info.status.as_str()
            )));
        }
        self.cancels
            .put(id, now_rfc3339().into())
            .await
            .map_err(unavailable)?;
        if info.status == JobStatus::Queued
            && self.cancel_queued(id, &mut info, entry.revision).await
        {
            return Ok(info);
        }
        self.client
            .publish(names::cancel(id), bytes::Bytes::new())
            .await
            .map_err(unavailable)?;
        tracing::info!(job = id, "cancellation sent to the cluster");
        Ok(info)
    }

    /// Cancels a job no node has claimed; whether it was still unclaimed.
    async fn cancel_queued(&self, id: &str, info: &mut JobInfo, revision: u64) -> bool {
        let status = StatusRecord {
            status: JobStatus::Cancelled,
            step: 0,
            t: 0.0,
            error: Some("cancelled while queued".into()),
        };
        crate::jobs::apply_status(info, &status);
        let record: bytes::Bytes = serde_json::to_vec(&*info).unwrap_or_default().into();
        if self.jobs.update(id, record, revision).await.is_err() {
            return false;
        }
        let done = Owner {
            node: None,
            epoch: 0,
            done: Some(info.clone()),
        };
        // The claim entry says it is done, so that a node that pulls the id only acks it.
        let _ = self.owners.put(id, done.to_bytes()).await;
        let terminal = StreamMessage::Status(status);
        let event = [(
            names::events(id, "status"),
            format!("{id}.s.end"),
            serde_json::to_vec(&terminal).unwrap_or_default(),
        )];
        publish_all(&self.js, &event).await;
        tracing::info!(job = id, "queued job cancelled in the cluster");
        true
    }

    /// Removes a finished job from the cluster: its files, events, claim and record; every
    /// node drops its local copy.
    pub async fn delete(&self, id: &str) -> Result<(), ApiError> {
        let info = self.info(id).await?;
        if !info.status.is_terminal() {
            return Err(ApiError::Conflict(format!(
                "job {id} is {}: cancel it first",
                info.status.as_str()
            )));
        }
        let owner = self.owners.get(id).await.map_err(unavailable)?;
        let epoch = owner
            .and_then(|o| Owner::from_bytes(&o))
            .map_or(0, |o| o.epoch);
        for name in [
            names::case_file(id),
            names::checkpoint_file(id),
            names::partial_file(id),
        ]
        .into_iter()
        .chain((1..=epoch).map(|e| names::recording_file(id, e)))
        {
            files::delete(&self.files, &name).await;
        }
        self.events
            .purge()
            .filter(names::all_events(id))
            .await
            .map_err(unavailable)?;
        let _ = self.owners.delete(id).await;
        let _ = self.cancels.delete(id).await;
        self.jobs.delete(id).await.map_err(unavailable)?;
        let _ = self
            .client
            .publish(names::delete(id), bytes::Bytes::new())
            .await;
        tracing::info!(job = id, "job deleted from the cluster");
        Ok(())
    }
}
