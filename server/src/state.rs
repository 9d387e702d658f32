//! `AppState`: what every handler shares.

use std::sync::Arc;

use tokio::sync::Semaphore;

use crate::jobs::Manager;

#[derive(Debug, Clone)]
pub struct AppState {
    pub jobs: Arc<Manager>,
    /// The bearer token of mutating endpoints, if any.
    pub token: Option<Arc<str>>,
    /// Largest request body in bytes.
    pub max_body: usize,
    /// One permit per recording read at once (`/diagnostics`, `/replay`, a stream's catch-up).
    pub heavy_reads: Arc<Semaphore>,
}
