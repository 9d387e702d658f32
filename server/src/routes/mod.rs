//! The REST and WebSocket routes of docs/design.md §2.

mod case_upload;
mod data;
mod export;
mod frames;
mod jobs;
mod meta;
mod nodes;
mod presets;
mod reference;
mod watch;

use std::sync::Arc;

use axum::extract::{DefaultBodyLimit, Request};
use axum::http::{header, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{middleware, Router};
use tower_http::trace::{DefaultMakeSpan, DefaultOnResponse, TraceLayer};
use tracing::Level;

use crate::error::{ApiError, PROBLEM_JSON};
use crate::ids;
use crate::state::AppState;

/// Longest request target (path and query) accepted, in bytes (414 beyond).
pub const MAX_URI_BYTES: usize = 8 * 1024;

/// The most of a bare error's body kept as the problem's detail.
const MAX_BARE_DETAIL: usize = 1024;

/// The application: every route, the token guard, the cross-origin guard, the body limit,
/// problem+json for every error and a tracing span per request.
pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/v1/health", get(meta::health))
        .route("/v1/schema/case", get(meta::case_schema))
        .route("/v1/nodes", get(nodes::list))
        .route("/v1/jobs", post(jobs::submit).get(jobs::list))
        .route("/v1/jobs/{id}", get(jobs::get).delete(jobs::delete))
        .route("/v1/jobs/{id}/cancel", post(jobs::cancel))
        .route("/v1/jobs/{id}/continue", post(jobs::continue_job))
        .route("/v1/jobs/{id}/diagnostics", get(data::diagnostics))
        .route("/v1/jobs/{id}/recording", get(data::recording))
        .route("/v1/jobs/{id}/stream", get(watch::stream))
        .route("/v1/jobs/{id}/replay", get(watch::replay))
        .route("/", get(crate::web::index))
        .route("/assets/{*path}", get(crate::web::asset))
        .route("/v1/jobs/{id}/reference", get(reference::reference))
        .route("/v1/presets", get(presets::list))
        .route("/v1/presets/{*name}", get(presets::get))
        .route("/v1/jobs/{id}/frames", get(frames::list))
        .route("/v1/jobs/{id}/frames/{k}", get(frames::frame))
        .route("/v1/jobs/{id}/export", get(export::export))
        .fallback(|| async { ApiError::NotFound("no such resource".into()) })
        .layer(middleware::from_fn_with_state(
            state.clone(),
            crate::auth::require_token,
        ))
        .layer(middleware::from_fn(crate::origin::same_origin))
        .layer(middleware::from_fn(problem_details))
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

/// Every error as problem+json: 414 for a request target longer than [`MAX_URI_BYTES`], and
/// the bare answers made outside the handlers (a path that does not decode, 400; a method a
/// route lacks, OPTIONS included, 405 with its `Allow`; a bad `Range`, 416 with its
/// `Content-Range`) rewritten with the same status, their text as the detail.
async fn problem_details(request: Request, next: Next) -> Response {
    let target = request
        .uri()
        .path_and_query()
        .map_or(0, |p| p.as_str().len());
    if target > MAX_URI_BYTES {
        return ApiError::Status {
            status: StatusCode::URI_TOO_LONG,
            detail: format!("the request target is {target} bytes long, beyond {MAX_URI_BYTES}"),
        }
        .into_response();
    }
    let response = next.run(request).await;
    let status = response.status();
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return response;
    }
    let (parts, body) = response.into_parts();
    let text = axum::body::to_bytes(body, MAX_BARE_DETAIL)
        .await
        .map(|b| String::from_utf8_lossy(&b).trim().to_string())
        .unwrap_or_default();
    let detail = if text.is_empty() {
        match status {
            StatusCode::METHOD_NOT_ALLOWED => "this resource does not take that method".into(),
            StatusCode::RANGE_NOT_SATISFIABLE => "the range is outside the file".into(),
            _ => status.canonical_reason().unwrap_or("error").to_string(),
        }
    } else {
        text
    };
    let mut problem = ApiError::Status { status, detail }.into_response();
    // What the answer said besides its body stands: `Allow`, `Content-Range`…
    for (name, value) in &parts.headers {
        if name != header::CONTENT_TYPE && name != header::CONTENT_LENGTH {
            problem
                .headers_mut()
                .entry(name)
                .or_insert_with(|| value.clone());
        }
    }
    problem
}
