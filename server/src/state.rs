//! `AppState`: what every handler shares.

use std::sync::Arc;
use std::time::Duration;

use tokio::sync::Semaphore;

use crate::auth::Auth;
use crate::cluster::Cluster;
use crate::error::ApiError;
use crate::jobs::{Job, Manager};

#[derive(Debug, Clone)]
pub struct AppState {
    pub jobs: Arc<Manager>,
    /// Who may read and change what.
    pub auth: Auth,
    /// Largest request body in bytes.
    pub max_body: usize,
    /// One permit per recording read at once (`/diagnostics`, `/replay`, a stream's catch-up).
    pub heavy_reads: Arc<Semaphore>,
    /// How long a client has to send a request body (408 after).
    pub body_timeout: Duration,
    /// Largest geometry file (and total) a case may carry, in bytes.
    pub max_geometry_bytes: u64,
    /// The cluster this server is a node of (`--cluster`); none when standalone.
    pub cluster: Option<Arc<Cluster>>,
    /// The address the API listens on.
    pub address: String,
    /// RFC 3339 time the server started.
    pub started: String,
}

impl AppState {
    /// A job whose files are read here: a local one, or in cluster mode a finished job of any
    /// node, fetched.
    pub async fn job(&self, id: &str) -> Result<Arc<Job>, ApiError> {
        match &self.cluster {
            Some(cluster) => cluster.local_job(id).await,
            None => self.jobs.get(id),
        }
    }
}
