//! Cluster mode (`sphd --cluster nats://…`): any number of sphd nodes as one service, sharing
//! everything but their run slots through NATS JetStream (docs/cluster.md).
//!
//! | what | where | why |
//! |---|---|---|
//! | submissions | stream `SPH_QUEUE` (work queue), subject `sph.queue`, consumer `workers` | each job id delivered to one node at a time; an unacknowledged one is delivered again after the lease |
//! | job records | KV `sph_jobs`, key = job id, value = `JobInfo` | every node serves list and status |
//! | claims | KV `sph_owners`, key = job id, value = [`Owner`] | compare-and-set on the revision fences a node that lost its claim |
//! | cancels | KV `sph_cancels` and core subject `sph.control.cancel.{id}` | the owner hears within milliseconds; a job moved later still sees it |
//! | deletes | core subject `sph.control.delete.{id}` | nodes drop their local copies |
//! | live stream | stream `SPH_EVENTS`, subjects `sph.events.{id}.{status,diagnostics,probes}` (diagnostics in batches: a JSON array per message) | a watcher on any node reads the history, then live, with an ordered consumer |
//! | files | object store `sph_files`: `{id}/case.json`, `{id}/checkpoint`, `{id}/partial`, `{id}/recording.{epoch}` | a node resuming a job, or serving a finished one, fetches them |
//! | nodes | KV `sph_nodes` (entries expire after the lease) | `GET /v1/nodes` |
//!
//! A node keeps its own data directory as a working copy: the jobs it runs are ordinary local
//! jobs of its [`Manager`], whose events a [`mirror`] forwards; finished jobs it is asked
//! about are fetched into it ([`localize`]).

mod api;
mod claim;
mod control;
mod files;
mod lease;
mod localize;
mod mirror;
mod names;
mod nodes;
mod owner;
mod watch;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use async_nats::jetstream::{self, kv, stream};

use crate::config::Config;
use crate::ids::now_rfc3339;
use crate::jobs::Manager;

pub use owner::Owner;

/// The stream messages of one event: a JSON array (a batch of diagnostics) or one object.
fn messages(payload: &[u8]) -> Vec<sph_proto::StreamMessage> {
    if payload.first() == Some(&b'[') {
        serde_json::from_slice(payload).unwrap_or_default()
    } else {
        serde_json::from_slice(payload)
            .map(|m| vec![m])
            .unwrap_or_default()
    }
}

/// One node's handle on the cluster.
#[derive(Debug)]
pub struct Cluster {
    client: async_nats::Client,
    js: jetstream::Context,
    jobs: kv::Store,
    owners: kv::Store,
    cancels: kv::Store,
    nodes: kv::Store,
    files: files::Files,
    events: stream::Stream,
    queue: stream::Stream,
    /// This node's name.
    pub node: String,
    /// The address its API listens on.
    address: String,
    started: String,
    lease: Duration,
    manager: Arc<Manager>,
    /// Set when the node leaves: no more claims, and running jobs are handed back.
    leaving: AtomicBool,
    /// Mirrors still writing (a leaving node waits for them).
    mirrors: AtomicUsize,
    /// One finished job fetched at a time (two readers of one job share the download).
    localizing: tokio::sync::Mutex<()>,
}

impl Cluster {
    /// Connects to NATS, creates what is missing (every node asks for the same streams,
    /// buckets and store, so that the first one creates them), and starts the node's tasks:
    /// claims, heartbeats and the control subscription.
    pub async fn join(
        config: &Config,
        manager: Arc<Manager>,
        address: String,
    ) -> anyhow::Result<Arc<Cluster>> {
        let url = config.cluster.clone().context("no --cluster given")?;
        let mut options = async_nats::ConnectOptions::new()
            .name(format!("sphd {address}"))
            .retry_on_initial_connect()
            .max_reconnects(None);
        if let Some(path) = &config.cluster_token_file {
            let token = std::fs::read_to_string(path)
                .with_context(|| format!("reading --cluster-token-file {}", path.display()))?;
            options = options.token(token.trim().to_string());
        }
        if let Some(path) = &config.cluster_creds {
            options = options
                .credentials_file(path)
                .await
                .with_context(|| format!("reading --cluster-creds {}", path.display()))?;
        }
        // One or more servers of one NATS cluster, comma-separated.
        let servers = url
            .split(',')
            .map(|s| s.trim().parse::<async_nats::ServerAddr>())
            .collect::<Result<Vec<_>, _>>()
            .with_context(|| format!("--cluster {url}: not a list of nats://HOST:PORT"))?;
        let client = tokio::time::timeout(Duration::from_secs(30), options.connect(servers))
            .await
            .with_context(|| format!("no NATS server answered at {url} within 30 s"))?
            .with_context(|| format!("connecting to NATS at {url}"))?;
        let js = jetstream::new(client.clone());
        let lease = Duration::from_secs(config.cluster_lease_seconds);
        let replicas = config.cluster_replicas as usize;
        let names::Created {
            jobs,
            owners,
            cancels,
            nodes,
            files,
            events,
            queue,
        } = names::create(&js, replicas, lease).await?;
        let node = config
            .node_name
            .clone()
            .unwrap_or_else(|| format!("node-{}", crate::ids::new_id().to_lowercase()));
        let cluster = Arc::new(Cluster {
            client,
            js,
            jobs,
            owners,
            cancels,
            nodes,
            files,
            events,
            queue,
            node,
            address,
            started: now_rfc3339(),
            lease,
            manager,
            leaving: AtomicBool::new(false),
            mirrors: AtomicUsize::new(0),
            localizing: tokio::sync::Mutex::new(()),
        });
        nodes::heartbeat_once(&cluster).await;
        tokio::spawn(nodes::heartbeats(Arc::clone(&cluster)));
        tokio::spawn(control::listen(Arc::clone(&cluster)).await?);
        tokio::spawn(claim::claims(Arc::clone(&cluster)).await?);
        tracing::info!(node = cluster.node, nats = url, "joined the cluster");
        Ok(cluster)
    }

    /// The node leaves: it claims no more jobs; its running ones stop at a checkpoint (the
    /// manager's shutdown), and their mirrors hand them back for another node to resume.
    pub fn leave(&self) {
        self.leaving.store(true, Ordering::Relaxed);
    }

    fn is_leaving(&self) -> bool {
        self.leaving.load(Ordering::Relaxed)
    }

    /// Waits, at most `timeout`, until every mirror has finished its writes, then removes this
    /// node from the list and flushes the connection.
    pub async fn drain(&self, timeout: Duration) {
        let deadline = tokio::time::Instant::now() + timeout;
        while self.mirrors.load(Ordering::Relaxed) > 0 && tokio::time::Instant::now() < deadline {
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        // NATS may be down: leaving must not wait for it past the grace period.
        let left = deadline.saturating_duration_since(tokio::time::Instant::now());
        let bye = async {
            let _ = self.nodes.purge(&self.node).await;
            let _ = self.client.flush().await;
        };
        let _ = tokio::time::timeout(left.max(Duration::from_millis(500)), bye).await;
    }
}
