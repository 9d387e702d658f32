//! Claims: while this node has a free run slot, it pulls the next job id from the work queue,
//! claims the job in `sph_owners` (a new epoch, by compare-and-set), fetches its case and,
//! when an earlier claim left one, its checkpoint and recording so far, and runs it as a local
//! job whose [`mirror`](super::mirror) writes back to the cluster. A second task per job holds
//! the [`Lease`].

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use async_nats::jetstream::{self, consumer, AckKind};
use futures_util::StreamExt;
use sph_proto::{JobInfo, JobStatus, StreamMessage};

use super::lease::{Lease, Renewal};
use super::mirror::{self, Published, Writer};
use super::{files, names, Cluster, Owner};
use crate::jobs::{Job, Pending};
use crate::stream::Hub;

/// The claim loop, once its consumer exists.
pub async fn claims(cluster: Arc<Cluster>) -> anyhow::Result<impl Future<Output = ()>> {
    let consumer: consumer::PullConsumer = cluster
        .queue
        .get_or_create_consumer(
            names::WORKERS,
            consumer::pull::Config {
                durable_name: Some(names::WORKERS.to_string()),
                ack_policy: consumer::AckPolicy::Explicit,
                ack_wait: cluster.lease,
                max_deliver: -1,
                ..Default::default()
            },
        )
        .await
        .map_err(|e| anyhow::anyhow!("creating the queue's consumer: {e}"))?;
    Ok(async move {
        loop {
            if cluster.is_leaving() {
                return;
            }
            let (running, waiting) = cluster.manager.load();
            if running + waiting >= cluster.manager.settings().max_jobs {
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
            let batch = consumer
                .fetch()
                .max_messages(1)
                .expires(Duration::from_secs(1))
                .messages()
                .await;
            let mut batch = match batch {
                Ok(batch) => batch,
                Err(e) => {
                    tracing::debug!(error = %e, "no pull from the queue");
                    tokio::time::sleep(Duration::from_millis(500)).await;
                    continue;
                }
            };
            while let Some(message) = batch.next().await {
                match message {
                    Ok(message) => claim(&cluster, message).await,
                    Err(e) => tracing::debug!(error = %e, "queue message not received"),
                }
            }
        }
    })
}

/// One delivery of a job id.
async fn claim(cluster: &Arc<Cluster>, message: jetstream::Message) {
    let id = String::from_utf8_lossy(&message.payload).to_string();
    if cluster.is_leaving() {
        let _ = message.ack_with(AckKind::Nak(None)).await;
        return;
    }
    match try_claim(cluster, &id, message).await {
        Ok(()) => {}
        Err(e) => tracing::warn!(job = id, error = format!("{e:#}"), "job not claimed"),
    }
}

async fn try_claim(
    cluster: &Arc<Cluster>,
    id: &str,
    message: jetstream::Message,
) -> anyhow::Result<()> {
    let Some(record) = cluster.jobs.entry(id).await? else {
        // Deleted: nothing to run.
        message.ack().await.map_err(|e| anyhow::anyhow!("{e}"))?;
        return Ok(());
    };
    let info: Option<JobInfo> = serde_json::from_slice(&record.value).ok();
    let Some(mut info) =
        info.filter(|_| record.operation == async_nats::jetstream::kv::Operation::Put)
    else {
        message.ack().await.map_err(|e| anyhow::anyhow!("{e}"))?;
        return Ok(());
    };
    let owner = cluster.owners.entry(id).await?;
    let current = owner
        .as_ref()
        .filter(|e| e.operation == async_nats::jetstream::kv::Operation::Put)
        .and_then(|e| Owner::from_bytes(&e.value).map(|o| (o, e.revision)));
    // Completed by a node that died before it acknowledged: finish what it left.
    if let Some((
        Owner {
            done: Some(done), ..
        },
        _,
    )) = &current
    {
        mirror::finish_completed(cluster, id, done, None, &message).await;
        return Ok(());
    }
    if info.status.is_terminal() {
        message.ack().await.map_err(|e| anyhow::anyhow!("{e}"))?;
        return Ok(());
    }
    // A holder may still be writing (its lease valid by its own clock) when the message comes
    // again early (NATS restarted, its timers with it): the claim waits until the entry has
    // gone a whole lease unrenewed, so that the holder's writes have stopped (they stop 80 %
    // of a lease after its last renewal was sent) before this node's begin.
    if let Some((Owner { node: Some(_), .. }, seen)) = &current {
        let deadline = tokio::time::Instant::now() + cluster.lease;
        while tokio::time::Instant::now() < deadline {
            tokio::time::sleep(cluster.lease / 4).await;
            let _ = message.ack_with(AckKind::Progress).await;
        }
        let now = cluster.owners.entry(id).await?.map(|e| e.revision);
        if now != Some(*seen) {
            tracing::info!(job = id, "its holder renewed its claim: left to it");
            let _ = message.ack_with(AckKind::Nak(Some(cluster.lease))).await;
            return Ok(());
        }
    }
    let epoch = current.as_ref().map_or(0, |(o, _)| o.epoch) + 1;
    let mine = Owner {
        node: Some(cluster.node.clone()),
        epoch,
        done: None,
    };
    let revision = match &current {
        Some((_, revision)) => cluster.owners.update(id, mine.to_bytes(), *revision).await,
        None => match &owner {
            // A deleted entry's revision stands for it.
            Some(deleted) => {
                cluster
                    .owners
                    .update(id, mine.to_bytes(), deleted.revision)
                    .await
            }
            None => cluster
                .owners
                .create(id, mine.to_bytes())
                .await
                .map_err(|e| {
                    async_nats::jetstream::kv::UpdateError::with_source(
                        async_nats::jetstream::kv::UpdateErrorKind::WrongLastRevision,
                        e,
                    )
                }),
        },
    };
    let revision = match revision {
        Ok(revision) => revision,
        Err(e) => {
            // Another node's claim or renewal came first: it holds the job.
            tracing::info!(job = id, error = %e, "claimed elsewhere");
            return Ok(());
        }
    };
    let lease = Arc::new(Lease::new(
        cluster.owners.clone(),
        id,
        &cluster.node,
        epoch,
        revision,
        cluster.lease,
    ));
    // The record, by compare-and-set: a cancel of the queued job and this claim cannot both win.
    if cluster
        .jobs
        .update(id, record.value.clone(), record.revision)
        .await
        .is_err()
    {
        tracing::info!(
            job = id,
            "its record changed while claimed: looked at again"
        );
        let _ = lease
            .write(&Owner {
                node: None,
                ..lease.held()
            })
            .await;
        let _ = message.ack_with(AckKind::Nak(None)).await;
        return Ok(());
    }
    if cluster.cancels.get(id).await?.is_some() {
        cancelled_before_running(cluster, &lease, &mut info, &message).await;
        return Ok(());
    }
    let message = Arc::new(message);
    let prepared = prepare(cluster, &mut info, epoch).await;
    let (case, case_json, start) = match prepared {
        Ok(p) => p,
        Err(Unready::Refused(reason)) => {
            // Not runnable (a case this node's limits refuse, a damaged checkpoint): the job
            // fails once, for every node.
            tracing::warn!(job = id, error = reason, "claimed job cannot run");
            failed_before_running(cluster, &lease, &mut info, reason, &message).await;
            return Ok(());
        }
        Err(Unready::Unreachable(e)) => {
            // NATS or the disk failed on the way: the claim is given up and the job handed on.
            tracing::warn!(
                job = id,
                error = format!("{e:#}"),
                "claimed job not fetched"
            );
            lease.end();
            let _ = lease
                .write(&Owner {
                    node: None,
                    ..lease.held()
                })
                .await;
            let _ = message
                .ack_with(AckKind::Nak(Some(Duration::from_secs(1))))
                .await;
            return Ok(());
        }
    };
    let published = published(cluster, id).await;
    let writer = Writer {
        cluster: Arc::clone(cluster),
        id: id.to_string(),
        lease: Arc::clone(&lease),
        message: Arc::clone(&message),
        published,
    };
    let (forward, job_tx) = mirror::start(writer);
    let settings = cluster.manager.settings();
    let hub = Arc::new(Hub::with_tail(settings.stream_buffer, settings.stream_tail));
    hub.publish(&StreamMessage::Status(crate::jobs::queued_status()));
    let job = Arc::new(Job::new(info.clone(), Some(hub)).forwarded_to(Arc::new(forward)));
    let _ = job_tx.send(Arc::clone(&job));
    tokio::spawn(hold(Arc::clone(cluster), lease, message, Arc::clone(&job)));
    cluster.manager.adopt(Pending {
        job,
        case,
        case_json,
        start,
    });
    tracing::info!(job = id, epoch, "claimed");
    Ok(())
}

/// Why a claimed job does not start.
enum Unready {
    /// It cannot run, on any node.
    Refused(String),
    /// Its files could not be fetched now.
    Unreachable(anyhow::Error),
}

impl From<anyhow::Error> for Unready {
    fn from(e: anyhow::Error) -> Unready {
        Unready::Unreachable(e)
    }
}

impl From<std::io::Error> for Unready {
    fn from(e: std::io::Error) -> Unready {
        Unready::Unreachable(e.into())
    }
}

impl From<tokio::task::JoinError> for Unready {
    fn from(e: tokio::task::JoinError) -> Unready {
        Unready::Unreachable(e.into())
    }
}

/// Fetches the case, and the checkpoint and recording so far of an earlier claim, into the
/// local store: the run's start.
async fn prepare(
    cluster: &Cluster,
    info: &mut JobInfo,
    epoch: u64,
) -> Result<(sph_proto::Case, String, sph_runner::Start), Unready> {
    let id = info.id.clone();
    let case_json = files::get_text(&cluster.files, &names::case_file(&id))
        .await?
        .ok_or_else(|| {
            Unready::Refused("the job's case is missing from the cluster's files".into())
        })?;
    let case = sph_proto::parse_case(&case_json, &cluster.manager.settings().limits)
        .map_err(|e| Unready::Refused(format!("the case is refused here: {e}")))?;
    let store = cluster.manager.store().clone();
    // A copy left from an earlier claim of this node is stale.
    let stale = store.clone();
    let stale_id = id.clone();
    tokio::task::spawn_blocking(move || stale.remove(&stale_id)).await??;
    {
        let (store, info, case_json) = (store.clone(), info.clone(), case_json.clone());
        tokio::task::spawn_blocking(move || store.create(&info, &case_json)).await??;
    }
    let download = store.dir(&id).join("checkpoint.download-whole");
    if epoch > 1 && files::get(&cluster.files, &names::checkpoint_file(&id), &download).await? {
        let checkpoint = sph_runner::checkpoint::Checkpoint::read(&download)
            .map_err(|e| Unready::Refused(format!("the stored checkpoint: {e}")))?;
        let dir = store.checkpoints(&id, cluster.manager.settings().checkpoint_keep);
        let path = dir.file(checkpoint.step(), sph_runner::checkpoint::Kind::Rolling);
        if let Some(parent) = path.parent() {
            tokio::fs::create_dir_all(parent).await?;
        }
        tokio::fs::rename(&download, &path).await?;
        files::get(
            &cluster.files,
            &names::partial_file(&id),
            &store.partial(&id),
        )
        .await?;
        info.resumed.push(sph_proto::Resumed {
            from_step: checkpoint.step(),
            at: crate::ids::now_rfc3339(),
            why: "moved".into(),
        });
        info.step = checkpoint.step();
        info.t = checkpoint.time();
        return Ok((
            case,
            case_json,
            sph_runner::Start::Restart(Box::new(checkpoint)),
        ));
    }
    Ok((case, case_json, sph_runner::Start::Fresh))
}

/// The last step of each kind an earlier claim published.
async fn published(cluster: &Cluster, id: &str) -> Published {
    let last = |kind: &'static str| async move {
        let message = cluster
            .events
            .get_last_raw_message_by_subject(&names::events(id, kind))
            .await
            .ok()?;
        match super::messages(&message.payload).pop()? {
            StreamMessage::Diagnostics(d) => Some(d.step),
            StreamMessage::Probes(p) => Some(p.step),
            _ => None,
        }
    };
    Published {
        diagnostics: last("diagnostics").await,
        probes: last("probes").await,
    }
}

/// Renews the lease every quarter lease until the claim ends; a lost claim stops the run.
/// A cancel whose notice this node missed (the job moved here after it) is found here.
async fn hold(
    cluster: Arc<Cluster>,
    lease: Arc<Lease>,
    message: Arc<jetstream::Message>,
    job: Arc<Job>,
) {
    loop {
        tokio::time::sleep(lease.period()).await;
        if lease.is_ended() {
            return;
        }
        let _ = message.ack_with(AckKind::Progress).await;
        if lease.renew().await == Err(Renewal::Fenced) {
            job.request_cancel();
            return;
        }
        if !job.cancel_requested() && matches!(cluster.cancels.get(&job.id).await, Ok(Some(_))) {
            job.request_cancel();
        }
    }
}

/// A job cancelled while it waited: completed as cancelled.
async fn cancelled_before_running(
    cluster: &Cluster,
    lease: &Lease,
    info: &mut JobInfo,
    message: &jetstream::Message,
) {
    let status = sph_proto::StatusRecord {
        status: JobStatus::Cancelled,
        step: 0,
        t: 0.0,
        error: Some("cancelled while queued".into()),
    };
    complete_unrun(cluster, lease, info, status, message).await;
}

async fn failed_before_running(
    cluster: &Cluster,
    lease: &Lease,
    info: &mut JobInfo,
    reason: String,
    message: &jetstream::Message,
) {
    let status = sph_proto::StatusRecord {
        status: JobStatus::Failed,
        step: info.step,
        t: info.t,
        error: Some(reason),
    };
    complete_unrun(cluster, lease, info, status, message).await;
}

async fn complete_unrun(
    cluster: &Cluster,
    lease: &Lease,
    info: &mut JobInfo,
    status: sph_proto::StatusRecord,
    message: &jetstream::Message,
) {
    crate::jobs::apply_status(info, &status);
    lease.end();
    let done = Owner {
        done: Some(info.clone()),
        ..lease.held()
    };
    if lease.write(&done).await.is_ok() {
        let terminal = StreamMessage::Status(status);
        mirror::finish_completed(cluster, &info.id, info, Some(&terminal), message).await;
    }
}
