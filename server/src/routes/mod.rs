//! The REST and WebSocket routes of DESIGN.md §2.

mod data;
mod jobs;
mod meta;
mod watch;

use std::sync::Arc;

use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};
use axum::{middleware, Router};
use tower_http::trace::{DefaultMakeSpan, DefaultOnResponse, TraceLayer};
use tracing::Level;

use crate::error::ApiError;
use crate::ids;
use crate::state::AppState;

/// The application: every route, the token guard, the body limit and a tracing span per request.
pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/v1/health", get(meta::health))
        .route("/v1/schema/case", get(meta::case_schema))
        .route("/v1/jobs", post(jobs::submit).get(jobs::list))
        .route("/v1/jobs/{id}", get(jobs::get).delete(jobs::delete))
        .route("/v1/jobs/{id}/cancel", post(jobs::cancel))
        .route("/v1/jobs/{id}/diagnostics", get(data::diagnostics))
        .route("/v1/jobs/{id}/recording", get(data::recording))
        .route("/v1/jobs/{id}/stream", get(watch::stream))
        .route("/v1/jobs/{id}/replay", get(watch::replay))
        .fallback(|| async { ApiError::NotFound("no such resource".into()) })
        .layer(middleware::from_fn_with_state(
            state.clone(),
            crate::auth::require_token,
        ))
        .layer(DefaultBodyLimit::max(state.max_body))
        .layer(
            TraceLayer::new_for_http()
                .make_span_with(DefaultMakeSpan::new().level(Level::INFO))
                .on_response(DefaultOnResponse::new().level(Level::INFO)),
        )
        .with_state(state)
}

/// A job id from the path: unknown unless it is a canonical id (so it is safe on disk too).
fn job_id(id: String) -> Result<String, ApiError> {
    if ids::is_valid(&id) {
        Ok(id)
    } else {
        Err(ApiError::NoSuchJob(id))
    }
}

/// A slot for reading a recording, or 503 when every one is taken.
fn heavy_read(state: &AppState) -> Result<tokio::sync::OwnedSemaphorePermit, ApiError> {
    Arc::clone(&state.heavy_reads)
        .try_acquire_owned()
        .map_err(|_| {
            ApiError::Busy(
                "too many recordings are being read at once (sphd --max-heavy-reads)".into(),
            )
        })
}

/// Runs blocking work (file system, parsing) off tokio's worker threads.
async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(ApiError::internal)?
}
