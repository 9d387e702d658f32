//! The names of the cluster's streams, buckets, store and subjects, and their creation.

use std::time::Duration;

use anyhow::Context;
use async_nats::jetstream::{self, kv, object_store, stream};

pub const QUEUE_STREAM: &str = "SPH_QUEUE";
pub const QUEUE_SUBJECT: &str = "sph.queue";
pub const WORKERS: &str = "workers";
pub const EVENTS_STREAM: &str = "SPH_EVENTS";
pub const JOBS: &str = "sph_jobs";
pub const OWNERS: &str = "sph_owners";
pub const CANCELS: &str = "sph_cancels";
pub const NODES: &str = "sph_nodes";
pub const FILES: &str = "sph_files";

/// The subject of a job's events of one kind (`status`, `diagnostics`, `probes`).
pub fn events(id: &str, kind: &str) -> String {
    format!("sph.events.{id}.{kind}")
}

/// Every event subject of a job.
pub fn all_events(id: &str) -> String {
    format!("sph.events.{id}.*")
}

pub fn cancel(id: &str) -> String {
    format!("sph.control.cancel.{id}")
}

pub fn delete(id: &str) -> String {
    format!("sph.control.delete.{id}")
}

pub const CONTROL: &str = "sph.control.>";

pub fn case_file(id: &str) -> String {
    format!("{id}/case.json")
}

pub fn checkpoint_file(id: &str) -> String {
    format!("{id}/checkpoint")
}

pub fn partial_file(id: &str) -> String {
    format!("{id}/partial")
}

/// The finished recording of the claim `epoch` that completed the job.
pub fn recording_file(id: &str, epoch: u64) -> String {
    format!("{id}/recording.{epoch}")
}

#[derive(Debug)]
pub struct Created {
    pub jobs: kv::Store,
    pub owners: kv::Store,
    pub cancels: kv::Store,
    pub nodes: kv::Store,
    pub files: super::files::Files,
    pub events: stream::Stream,
    pub queue: stream::Stream,
}

/// Gets, or creates with `replicas`, everything the cluster uses.
pub async fn create(
    js: &jetstream::Context,
    replicas: usize,
    lease: Duration,
) -> anyhow::Result<Created> {
    let bucket = |name: &str, max_age: Duration| kv::Config {
        bucket: name.to_string(),
        history: 1,
        max_age,
        storage: stream::StorageType::File,
        num_replicas: replicas,
        ..Default::default()
    };
    let jobs = key_value(js, bucket(JOBS, Duration::ZERO)).await?;
    let owners = key_value(js, bucket(OWNERS, Duration::ZERO)).await?;
    let cancels = key_value(js, bucket(CANCELS, Duration::ZERO)).await?;
    // A node that stops beating is gone once its entry is older than the lease.
    let nodes = key_value(js, bucket(NODES, lease)).await?;
    let files = match js.get_object_store(FILES).await {
        Ok(store) => store,
        Err(_) => js
            .create_object_store(object_store::Config {
                bucket: FILES.to_string(),
                storage: stream::StorageType::File,
                num_replicas: replicas,
                ..Default::default()
            })
            .await
            .context("creating the object store")?,
    };
    let events = js
        .get_or_create_stream(stream::Config {
            name: EVENTS_STREAM.to_string(),
            subjects: vec!["sph.events.>".to_string()],
            storage: stream::StorageType::File,
            num_replicas: replicas,
            // A republished step (a retry after a lost acknowledgement) is stored once.
            duplicate_window: Duration::from_secs(120),
            allow_direct: true,
            ..Default::default()
        })
        .await
        .context("creating the events stream")?;
    let queue = js
        .get_or_create_stream(stream::Config {
            name: QUEUE_STREAM.to_string(),
            subjects: vec![QUEUE_SUBJECT.to_string()],
            retention: stream::RetentionPolicy::WorkQueue,
            storage: stream::StorageType::File,
            num_replicas: replicas,
            duplicate_window: Duration::from_secs(120),
            ..Default::default()
        })
        .await
        .context("creating the queue stream")?;
    Ok(Created {
        jobs,
        owners,
        cancels,
        nodes,
        files: super::files::Files(files),
        events,
        queue,
    })
}

/// A key-value bucket, by its stream (the layout of NATS's ADR-8, as `create_key_value`
/// makes it): the client's own creation first asks the account for limits that a 2.9 server
/// answers in a form it does not parse.
async fn key_value(js: &jetstream::Context, config: kv::Config) -> anyhow::Result<kv::Store> {
    let name = config.bucket.clone();
    if let Ok(store) = js.get_key_value(name.clone()).await {
        return Ok(store);
    }
    let duplicate_window = if config.max_age.is_zero() {
        Duration::from_secs(120)
    } else {
        config.max_age.min(Duration::from_secs(120))
    };
    let created = js
        .get_or_create_stream(stream::Config {
            name: format!("KV_{name}"),
            subjects: vec![format!("$KV.{name}.>")],
            max_messages_per_subject: config.history.max(1),
            max_age: config.max_age,
            storage: config.storage,
            num_replicas: config.num_replicas.max(1),
            allow_rollup: true,
            deny_delete: true,
            allow_direct: true,
            discard: stream::DiscardPolicy::New,
            duplicate_window,
            ..Default::default()
        })
        .await;
    if let Err(e) = created {
        anyhow::bail!("creating the key-value bucket {name}: {e}");
    }
    js.get_key_value(name.clone())
        .await
        .map_err(|e| anyhow::anyhow!("opening the key-value bucket {name}: {e}"))
}

/// The keys of a bucket, from its stream's subjects: one request, which ends however often
/// the bucket is written (the client's `keys()` follows the bucket with a consumer until it
/// has caught up, which it never does while a key is put every second). Deleted keys are
/// listed too; their values read as none.
pub async fn keys(store: &kv::Store) -> anyhow::Result<Vec<String>> {
    use futures_util::StreamExt;
    let prefix = format!("$KV.{}.", store.name);
    let mut subjects = store
        .stream
        .info_with_subjects(format!("{prefix}>"))
        .await
        .with_context(|| format!("listing the bucket {}", store.name))?;
    let mut keys = Vec::new();
    while let Some(next) = subjects.next().await {
        let (subject, _) = next.with_context(|| format!("listing the bucket {}", store.name))?;
        if let Some(key) = subject.strip_prefix(&prefix) {
            keys.push(key.to_string());
        }
    }
    Ok(keys)
}
