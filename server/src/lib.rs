//! `sph-server`: `sphd`, the HTTP/WebSocket server of the SPH simulation service.
//!
//! [`app`] builds the axum application (the routes of docs/design.md §2) from an [`AppState`];
//! [`serve`] runs it on a bound listener until SIGINT or SIGTERM, so that tests can bind
//! 127.0.0.1:0. Jobs run one driver thread each on a shared rayon pool (never on tokio's
//! threads), wait in a FIFO queue for one of `--max-jobs` slots, stream their messages to any
//! number of WebSocket watchers and are recorded to MCAP under `DATA/jobs/{id}/`.
//!
//! | route | answer |
//! |---|---|
//! | `POST /v1/jobs` | 202 + `Location` + `JobInfo`; 400 / 422 with `errors: [{pointer, detail}]`; 413; 503 + `Retry-After` |
//! | `GET /v1/jobs?limit=&cursor=` | `JobList`, newest first (ids are ULIDs); `next_cursor` while more remain |
//! | `GET /v1/jobs/{id}` | `JobInfo`; `step` and `t` are live while the job runs |
//! | `POST /v1/jobs/{id}/cancel` | 202 + `JobInfo` (a queued job is cancelled at once, a running one at its next step); 409 when finished |
//! | `DELETE /v1/jobs/{id}` | 204; 409 while queued or running (cancel first) |
//! | `GET /v1/jobs/{id}/stream?every=N&frames=true` | WebSocket: history from the first message, then live; a finished job's from its recording; `frame` messages with `frames=true` |
//! | `GET /v1/jobs/{id}/diagnostics` | NDJSON, one `diagnostics` stream message (with `type`) per step |
//! | `GET /v1/jobs/{id}/recording` | `application/x-mcap`, Range supported; 409 until finished, 404 without one |
//! | `GET /v1/jobs/{id}/replay?speed=X&every=N` | WebSocket: the recording paced by sim time / X (0: no pauses); 409 until finished |
//! | `GET /v1/jobs/{id}/frames?kind=` | the frame list `{dimension, fields, complete, frames}` (docs/frames.md) |
//! | `GET /v1/jobs/{id}/frames/{k}?fields=&precision=&kind=` | one frame (`k` or `latest`), `application/x-sph-frame` ([`frames::format`]) |
//! | `GET /v1/presets`, `GET /v1/presets/{name}` | the embedded preset cases; one case's JSON |
//! | `GET /v1/health`, `GET /v1/schema/case` | `{status, running, queued}`; the case's JSON Schema |
//! | `GET /`, `GET /assets/{path}` | the dashboard ([`web`]): embedded files, `ETag`, 304, open without a token |
//!
//! Every error is `application/problem+json` ([`ApiError`]). With `--token` (or
//! `--token-file`), every request but `GET /v1/health` and the dashboard's files needs `Authorization: Bearer TOKEN`
//! (401 otherwise); `--read-token` allows reads only, `--public-read` leaves reads open
//! ([`auth`]). WebSocket clients may offer the token as the subprotocol `bearer.TOKEN`
//! beside `sph.v1`.
//!
//! A live stream starts with the job's `queued` status, then `running`, every step's
//! diagnostics and the terminal status, then a normal close; a recording (and so a replay)
//! starts at `running`. At start-up a job that was queued or running takes the final status
//! of its recovered partial recording (`failed`, "interrupted", at the last recorded step, or
//! the terminal status the file already held when the crash came while closing it), or is
//! failed "interrupted" when it has no recording; a job that was queued is queued again, in
//! its original order. On SIGTERM/SIGINT the running jobs are stopped at their next step and
//! their recordings closed ([`serve_until`]).

pub mod auth;
pub mod cluster;
pub mod config;
mod connections;
pub mod error;
pub mod frames;
pub mod ids;
pub mod jobs;
mod origin;
pub mod recorded;
mod routes;
pub mod state;
pub mod stream;
pub mod web;

use std::future::Future;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context;
use axum::Router;

pub use auth::Auth;
pub use config::Config;
use connections::ConnectionLimits;
pub use error::ApiError;
pub use routes::MAX_URI_BYTES;
pub use state::AppState;

use jobs::{Manager, Settings, Store};

/// The application: every route over `state`.
pub fn app(state: AppState) -> Router {
    routes::router(state)
}

/// Opens the data directory (loading its jobs and queuing again those that were waiting),
/// builds the rayon pool and the shared state. Bad tokens are refused here.
pub fn state(config: &Config) -> anyhow::Result<AppState> {
    let auth = Auth::from_config(config)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads)
        .thread_name(|i| format!("sph-rayon-{i}"))
        .build()
        .context("building the rayon pool")?;
    let store = match config.cluster {
        Some(_) => {
            // A node's jobs live in the cluster; `DATA/cluster/` is only its working copy,
            // cleared at start (the jobs it ran are handed to other nodes by their leases).
            // A standalone server's `DATA/jobs/` beside it is left alone.
            let working = config.data.join("cluster");
            let jobs = working.join("jobs");
            if jobs.exists() {
                std::fs::remove_dir_all(&jobs)
                    .with_context(|| format!("clearing the working copy {}", jobs.display()))?;
            }
            Store::open(&working)?
        }
        None => Store::open(&config.data)?,
    };
    let settings = Settings {
        limits: config.limits(),
        max_jobs: config.max_jobs as usize,
        max_queue: config.queue,
        max_recording_bytes: config.max_recording_bytes,
        stream_buffer: usize::try_from(config.stream_buffer).unwrap_or(usize::MAX),
        stream_tail: usize::try_from(config.stream_tail).unwrap_or(usize::MAX),
        min_free_bytes: config.min_free_bytes,
        checkpoint_every: std::time::Duration::from_secs(config.checkpoint_every),
        checkpoint_keep: config.checkpoint_keep as usize,
    };
    let jobs = Arc::new(Manager::open(store, pool, settings)?);
    jobs.start();
    Ok(AppState {
        jobs,
        auth,
        max_body: config.max_body,
        heavy_reads: Arc::new(tokio::sync::Semaphore::new(
            usize::try_from(config.max_heavy_reads).unwrap_or(4096),
        )),
        body_timeout: Duration::from_secs(config.body_timeout_seconds),
        max_geometry_bytes: config.max_geometry_bytes,
        cluster: None,
        address: String::new(),
        started: ids::now_rfc3339(),
    })
}

/// Serves `config`'s application on `listener` until ctrl-c (SIGINT) or SIGTERM.
pub async fn serve(listener: tokio::net::TcpListener, config: Config) -> anyhow::Result<()> {
    serve_until(listener, config, shutdown_signal()).await
}

/// Resolves on SIGINT or (on Unix) SIGTERM, the signal `docker stop` sends.
async fn shutdown_signal() {
    let interrupt = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let terminate = async {
        use tokio::signal::unix::{signal, SignalKind};
        match signal(SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = interrupt => {}
        () = terminate => {}
    }
    tracing::info!("shutting down");
}

/// Serves until `shutdown` resolves. Then it stops accepting connections and jobs, stops
/// each running job at its next step after a checkpoint (it stays `running` on disk, its
/// recording `.partial`, and resumes at the next start), lets the requests in flight finish, and returns once all
/// that is done or `--shutdown-grace-seconds` have passed, whichever comes first. Queued jobs
/// stay queued on disk and run after the next start.
pub async fn serve_until(
    listener: tokio::net::TcpListener,
    config: Config,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> anyhow::Result<()> {
    let grace = Duration::from_secs(config.shutdown_grace_seconds);
    let limits = ConnectionLimits {
        max_connections: config.max_connections,
        header_timeout: Duration::from_secs(config.header_timeout_seconds),
    };
    let address = listener.local_addr().context("reading the bound address")?;
    let cluster_config = config.cluster.is_some().then(|| config.clone());
    let mut state = tokio::task::spawn_blocking(move || state(&config))
        .await
        .context("loading the jobs")??;
    state.address = address.to_string();
    if let Some(config) = cluster_config {
        let cluster =
            cluster::Cluster::join(&config, Arc::clone(&state.jobs), state.address.clone()).await?;
        state.cluster = Some(cluster);
    }
    tracing::info!(%address, "sphd serving");
    let jobs = Arc::clone(&state.jobs);
    let cluster = state.cluster.clone();
    let connections = connections::serve(listener, app(state), limits, shutdown).await;
    let started = Instant::now();
    jobs.shut_down();
    if let Some(cluster) = &cluster {
        cluster.leave();
    }
    connections.stop();
    let jobs_done = tokio::task::spawn_blocking(move || jobs.wait_idle(grace));
    let jobs_done = jobs_done.await.unwrap_or(false);
    if let Some(cluster) = &cluster {
        // The stopped jobs' mirrors hand them back at their checkpoints.
        cluster.drain(grace.saturating_sub(started.elapsed())).await;
    }
    let left = grace.saturating_sub(started.elapsed());
    let drained = connections.drained(left).await;
    if !(jobs_done && drained) {
        tracing::warn!(
            jobs_done,
            connections_closed = drained,
            grace_seconds = grace.as_secs(),
            "exiting at the end of the grace period"
        );
    }
    tracing::info!(seconds = started.elapsed().as_secs_f64(), "stopped");
    Ok(())
}
