//! `Mirror`: a claimed job's run as the cluster sees it. The driver thread tells it each stream
//! message, checkpoint and the run's end ([`Forward`]); one task per job writes them to
//! JetStream in that order, each write only while the [`Lease`] is valid:
//! - messages to `sph.events.{id}.{kind}`, the diagnostics of up to 50 ms in one message (a
//!   JSON array), each with a message id naming its steps (a retry is stored once), without
//!   the steps an earlier claim already published (a resumed run computes them again, bit
//!   for bit);
//! - the job's record to `sph_jobs`, at each status and at most once a second in between;
//! - at each checkpoint, the recording so far and then the checkpoint to the object store
//!   (in that order, so that a stored checkpoint always has its recording);
//! - at the end, the recording, then the claim's completion (a compare-and-set: a job
//!   completes once), the record, the terminal status, and the queue message's ack. A run
//!   stopped by the node leaving hands the job back instead: the claim released, the message
//!   refused for another node to take at once.

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use async_nats::jetstream::{self, AckKind};
use sph_proto::{JobInfo, StreamMessage};
use sph_runner::checkpoint::Written;
use tokio::sync::mpsc;

use super::lease::{Lease, Renewal};
use super::{files, names, Cluster, Owner};
use crate::jobs::{Forward, Job};

/// Most messages published before their acknowledgements are awaited.
const BATCH: usize = 256;
/// Longest a message waits for others to go out with it (a live watcher's added latency).
const LINGER: Duration = Duration::from_millis(50);
/// Longest wait between two updates of a running job's record.
const RECORD_EVERY: Duration = Duration::from_secs(1);
/// Pause before a write that failed is tried again.
const RETRY: Duration = Duration::from_millis(250);

#[derive(Debug)]
enum Note {
    Message(StreamMessage),
    Checkpoint {
        path: std::path::PathBuf,
        step: u64,
        t: f64,
    },
    Ended(JobInfo),
}

/// The driver thread's side: sends never block the run.
#[derive(Debug)]
pub struct Mirror {
    notes: mpsc::UnboundedSender<Note>,
}

impl Forward for Mirror {
    fn message(&self, message: &StreamMessage) {
        if !matches!(
            message,
            StreamMessage::Frame(_) | StreamMessage::Lagged { .. }
        ) {
            let _ = self.notes.send(Note::Message(message.clone()));
        }
    }

    fn checkpoint(&self, written: &Written, t: f64) {
        let _ = self.notes.send(Note::Checkpoint {
            path: written.path.clone(),
            step: written.step,
            t,
        });
    }

    fn ended(&self, info: &JobInfo) {
        let _ = self.notes.send(Note::Ended(info.clone()));
    }
}

/// The steps an earlier claim of the job already published, per kind.
#[derive(Debug, Default, Clone, Copy)]
pub struct Published {
    pub diagnostics: Option<u64>,
    pub probes: Option<u64>,
}

/// The writing side of one claimed job.
#[derive(Debug)]
pub struct Writer {
    pub cluster: Arc<Cluster>,
    pub id: String,
    pub lease: Arc<Lease>,
    pub message: Arc<jetstream::Message>,
    pub published: Published,
}

/// Starts the mirror of a job whose run has not started yet; `job` is given later, once made
/// with the returned [`Mirror`].
pub fn start(writer: Writer) -> (Mirror, tokio::sync::oneshot::Sender<Arc<Job>>) {
    let (notes, rx) = mpsc::unbounded_channel();
    let (job_tx, job_rx) = tokio::sync::oneshot::channel();
    writer.cluster.mirrors.fetch_add(1, Ordering::Relaxed);
    tokio::spawn(async move {
        let cluster = Arc::clone(&writer.cluster);
        if let Ok(job) = job_rx.await {
            writer.run(rx, job).await;
        }
        cluster.mirrors.fetch_sub(1, Ordering::Relaxed);
    });
    (Mirror { notes }, job_tx)
}

/// The lease was lost: nothing more is written.
struct Fenced;

impl Writer {
    async fn run(mut self, mut rx: mpsc::UnboundedReceiver<Note>, job: Arc<Job>) {
        let mut last_record = tokio::time::Instant::now();
        let mut terminal = None;
        let mut pending = None;
        let outcome: Result<JobInfo, Fenced> = loop {
            let next = match pending.take() {
                Some(note) => Some(note),
                None => rx.recv().await,
            };
            let Some(note) = next else {
                break Err(Fenced);
            };
            let result = match note {
                Note::Message(first) => {
                    // The steps of the next LINGER go out together: one stored message per
                    // batch of diagnostics, not per step.
                    let deadline = tokio::time::Instant::now() + LINGER;
                    let mut batch = vec![first];
                    while batch.len() < BATCH && !is_terminal(&batch[batch.len() - 1]) {
                        match tokio::time::timeout_at(deadline, rx.recv()).await {
                            Ok(Some(Note::Message(m))) => batch.push(m),
                            Ok(Some(other)) => {
                                pending = Some(other);
                                break;
                            }
                            Ok(None) | Err(_) => break,
                        }
                    }
                    // The terminal status waits for the claim's completion.
                    if let Some(i) = batch.iter().position(is_terminal) {
                        terminal = Some(batch.remove(i));
                    }
                    let status = batch.iter().any(|m| matches!(m, StreamMessage::Status(_)));
                    let published = self.publish(&batch).await;
                    if published.is_ok()
                        && (status || last_record.elapsed() >= RECORD_EVERY)
                        && terminal.is_none()
                    {
                        last_record = tokio::time::Instant::now();
                        self.record(&job.info()).await
                    } else {
                        published
                    }
                }
                Note::Checkpoint { path, step, t } => self.checkpoint(&path, step, t).await,
                Note::Ended(info) => {
                    tracing::debug!(job = self.id, "run ended");
                    break Ok(info);
                }
            };
            if result.is_err() {
                break Err(Fenced);
            }
        };
        match outcome {
            Ok(info) if info.status.is_terminal() => {
                if self.complete(&info, terminal).await.is_ok() {
                    return;
                }
            }
            Ok(info) => {
                if self.hand_back(&info).await.is_ok() {
                    self.cluster.manager.forget(&self.id);
                    return;
                }
            }
            Err(Fenced) => {}
        }
        // Fenced: the run stops, writing nothing more; its local copy goes.
        tracing::warn!(job = self.id, "another node holds the job: this run stops");
        job.request_cancel();
        while let Some(note) = rx.recv().await {
            if matches!(note, Note::Ended(_)) {
                break;
            }
        }
        self.lease.end();
        self.cluster.manager.forget(&self.id);
    }

    /// Waits until the lease allows writing.
    async fn writable(&self) -> Result<(), Fenced> {
        let mut waited = false;
        loop {
            if self.lease.is_fenced() {
                return Err(Fenced);
            }
            if self.lease.valid() {
                return Ok(());
            }
            if !waited {
                tracing::debug!(job = self.id, "waiting for the lease to be renewed");
                waited = true;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Publishes `batch` in order, again until JetStream has stored all of it: each run of
    /// consecutive diagnostics as one message (a JSON array), every other message alone.
    async fn publish(&mut self, batch: &[StreamMessage]) -> Result<(), Fenced> {
        let mut fresh = Vec::new();
        let mut run: Vec<&StreamMessage> = Vec::new();
        for m in batch {
            match m {
                StreamMessage::Diagnostics(d) => {
                    if self.published.diagnostics.is_some_and(|s| d.step <= s) {
                        continue;
                    }
                    self.published.diagnostics = Some(d.step);
                    run.push(m);
                }
                other => {
                    fresh.extend(self.diagnostics_event(&run));
                    run.clear();
                    fresh.extend(self.event(other));
                }
            }
        }
        fresh.extend(self.diagnostics_event(&run));
        if fresh.is_empty() {
            return Ok(());
        }
        loop {
            self.writable().await?;
            if publish_all(&self.cluster.js, &fresh).await {
                return Ok(());
            }
            tokio::time::sleep(RETRY).await;
        }
    }

    /// A run of diagnostics as one event, its id naming its first and last step.
    fn diagnostics_event(&self, run: &[&StreamMessage]) -> Option<(String, String, Vec<u8>)> {
        let step = |m: &StreamMessage| match m {
            StreamMessage::Diagnostics(d) => d.step,
            _ => 0,
        };
        let (first, last) = (run.first()?, run.last()?);
        let id = &self.id;
        let msg_id = format!("{id}.d.{}-{}", step(first), step(last));
        let bytes = serde_json::to_vec(run).ok()?;
        Some((names::events(id, "diagnostics"), msg_id, bytes))
    }

    /// A probes or status message's subject, id and bytes; none for a step an earlier claim
    /// published.
    fn event(&mut self, m: &StreamMessage) -> Option<(String, String, Vec<u8>)> {
        let id = &self.id;
        let (kind, msg_id) = match m {
            StreamMessage::Probes(p) => {
                if self.published.probes.is_some_and(|s| p.step <= s) {
                    return None;
                }
                self.published.probes = Some(p.step);
                ("probes", format!("{id}.p.{}", p.step))
            }
            StreamMessage::Status(s) => (
                "status",
                match s.status.is_terminal() {
                    true => format!("{id}.s.end"),
                    false => format!(
                        "{id}.s.{}.{}.{}",
                        self.lease.epoch,
                        s.status.as_str(),
                        s.step
                    ),
                },
            ),
            StreamMessage::Diagnostics(_)
            | StreamMessage::Frame(_)
            | StreamMessage::Lagged { .. } => return None,
        };
        let bytes = serde_json::to_vec(m).ok()?;
        Some((names::events(id, kind), msg_id, bytes))
    }

    /// Writes the job's record.
    async fn record(&self, info: &JobInfo) -> Result<(), Fenced> {
        let bytes: bytes::Bytes = serde_json::to_vec(info).unwrap_or_default().into();
        loop {
            self.writable().await?;
            match self.cluster.jobs.put(&self.id, bytes.clone()).await {
                Ok(_) => return Ok(()),
                Err(e) => tracing::warn!(job = self.id, error = %e, "record not written"),
            }
            tokio::time::sleep(RETRY).await;
        }
    }

    /// Stores the recording so far, then the checkpoint of `step`.
    async fn checkpoint(
        &self,
        checkpoint: &std::path::Path,
        step: u64,
        t: f64,
    ) -> Result<(), Fenced> {
        let partial = self.cluster.manager.store().partial(&self.id);
        loop {
            self.writable().await?;
            let stored = async {
                if partial.exists() {
                    files::put(
                        &self.cluster.files,
                        &names::partial_file(&self.id),
                        &partial,
                    )
                    .await?;
                }
                files::put(
                    &self.cluster.files,
                    &names::checkpoint_file(&self.id),
                    checkpoint,
                )
                .await
            };
            match stored.await {
                Ok(bytes) => {
                    tracing::debug!(job = self.id, step, t, bytes, "checkpoint stored");
                    return Ok(());
                }
                // Rolled away meanwhile: the next one will be stored.
                Err(_) if !checkpoint.exists() => return Ok(()),
                Err(e) => tracing::warn!(
                    job = self.id,
                    error = format!("{e:#}"),
                    "checkpoint not stored"
                ),
            }
            tokio::time::sleep(RETRY).await;
        }
    }

    /// The run ended: the recording, the claim completed, the record, the terminal status,
    /// the ack.
    async fn complete(
        &mut self,
        info: &JobInfo,
        terminal: Option<StreamMessage>,
    ) -> Result<(), Fenced> {
        let recording = self.cluster.manager.store().recording(&self.id);
        let name = names::recording_file(&self.id, self.lease.epoch);
        if recording.exists() {
            loop {
                self.writable().await?;
                match files::put(&self.cluster.files, &name, &recording).await {
                    Ok(_) => break,
                    Err(e) => tracing::warn!(
                        job = self.id,
                        error = format!("{e:#}"),
                        "recording not stored"
                    ),
                }
                tokio::time::sleep(RETRY).await;
            }
        }
        tracing::debug!(job = self.id, "recording stored");
        self.lease.end();
        let done = Owner {
            done: Some(info.clone()),
            ..self.lease.held()
        };
        loop {
            match self.lease.write(&done).await {
                Ok(()) => break,
                Err(Renewal::Fenced) => {
                    files::delete(&self.cluster.files, &name).await;
                    return Err(Fenced);
                }
                Err(Renewal::Unreachable) => tokio::time::sleep(RETRY).await,
            }
        }
        finish_completed(
            &self.cluster,
            &self.id,
            info,
            terminal.as_ref(),
            &self.message,
        )
        .await;
        tracing::info!(
            job = self.id,
            status = info.status.as_str(),
            "job completed in the cluster"
        );
        Ok(())
    }

    /// The node leaves: the record as it stands, the claim released, the message refused.
    async fn hand_back(&self, info: &JobInfo) -> Result<(), Fenced> {
        self.record(info).await?;
        self.lease.end();
        let released = Owner {
            node: None,
            ..self.lease.held()
        };
        for _ in 0..20 {
            match self.lease.write(&released).await {
                Ok(()) => break,
                Err(Renewal::Fenced) => return Err(Fenced),
                Err(Renewal::Unreachable) => tokio::time::sleep(RETRY).await,
            }
        }
        let _ = self.message.ack_with(AckKind::Nak(None)).await;
        tracing::info!(
            job = self.id,
            step = info.step,
            "job handed back at a checkpoint"
        );
        Ok(())
    }
}

/// What follows a job's completion, done again by whoever finds the completion without them
/// (the completing node died between): the record, the terminal status (its message id
/// makes it once), the queue message's ack.
pub async fn finish_completed(
    cluster: &Cluster,
    id: &str,
    info: &JobInfo,
    terminal: Option<&StreamMessage>,
    message: &jetstream::Message,
) {
    let bytes: bytes::Bytes = serde_json::to_vec(info).unwrap_or_default().into();
    for _ in 0..40 {
        if cluster.jobs.put(id, bytes.clone()).await.is_ok() {
            break;
        }
        tokio::time::sleep(RETRY).await;
    }
    let status = terminal.cloned().unwrap_or_else(|| {
        StreamMessage::Status(sph_proto::StatusRecord {
            status: info.status,
            step: info.step,
            t: info.t,
            error: info.error.clone(),
        })
    });
    let event = vec![(
        names::events(id, "status"),
        format!("{id}.s.end"),
        serde_json::to_vec(&status).unwrap_or_default(),
    )];
    for _ in 0..40 {
        if publish_all(&cluster.js, &event).await {
            break;
        }
        tokio::time::sleep(RETRY).await;
    }
    for _ in 0..40 {
        if message.double_ack().await.is_ok() {
            break;
        }
        tokio::time::sleep(RETRY).await;
    }
}

/// Publishes every `(subject, message id, bytes)` and awaits their acknowledgements: whether
/// all were stored.
pub async fn publish_all(js: &jetstream::Context, events: &[(String, String, Vec<u8>)]) -> bool {
    let mut acks = Vec::with_capacity(events.len());
    for (subject, msg_id, bytes) in events {
        let publish = jetstream::message::PublishMessage::build()
            .payload(bytes.clone().into())
            .message_id(msg_id);
        match js.send_publish(subject.clone(), publish).await {
            Ok(ack) => acks.push(ack),
            Err(e) => {
                tracing::warn!(error = %e, "event not published");
                return false;
            }
        }
    }
    for ack in acks {
        if let Err(e) = ack.await {
            tracing::warn!(error = %e, "event not acknowledged");
            return false;
        }
    }
    true
}

fn is_terminal(m: &StreamMessage) -> bool {
    matches!(m, StreamMessage::Status(s) if s.status.is_terminal())
}
