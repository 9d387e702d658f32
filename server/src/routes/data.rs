//! A job's data: its diagnostics as NDJSON and its MCAP recording (with Range support).

use axum::body::Body;
use axum::extract::{Path, Request, State};
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use tower::ServiceExt;
use tower_http::services::ServeFile;

use super::{blocking, job_id};
use crate::error::ApiError;
use crate::recorded;
use crate::state::AppState;
use crate::stream::{Item, Kind};

pub const NDJSON: &str = "application/x-ndjson";
pub const MCAP: &str = "application/x-mcap";

/// `GET /v1/jobs/{id}/diagnostics`: every step's diagnostics message so far, one per line
/// (the stream's `diagnostics` messages, `type` included). Live jobs answer from memory,
/// finished ones from their recording; a job that never ran has none.
pub async fn diagnostics(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let job = state.jobs.get(&job_id(id)?)?;
    let path = state.jobs.store().recording(&job.id);
    let body = blocking(move || {
        let items: Vec<Item> = match job.hub() {
            Some(hub) => hub.diagnostics(),
            None if !path.exists() => Vec::new(),
            None => recorded::messages(&path)
                .map_err(ApiError::Internal)?
                .into_iter()
                .map(|m| m.item)
                .filter(|i| matches!(i.kind, Kind::Diagnostics { .. }))
                .collect(),
        };
        let mut body = Vec::with_capacity(items.iter().map(|i| i.text.len() + 1).sum());
        for item in &items {
            body.extend_from_slice(item.text.as_str().as_bytes());
            body.push(b'\n');
        }
        Ok(body)
    })
    .await?;
    Ok(([(header::CONTENT_TYPE, NDJSON)], body).into_response())
}

/// `GET /v1/jobs/{id}/recording`: the finished job's MCAP file; 409 while it is being written.
pub async fn recording(
    State(state): State<AppState>,
    Path(id): Path<String>,
    request: Request,
) -> Result<Response, ApiError> {
    let job = state.jobs.get(&job_id(id)?)?;
    let status = job.status();
    if !status.is_terminal() {
        return Err(ApiError::Conflict(format!(
            "job {} is {}: its recording is not finished",
            job.id,
            status.as_str()
        )));
    }
    let mut path = state.jobs.store().recording(&job.id);
    if !tokio::fs::try_exists(&path).await.unwrap_or(false) {
        // A recording that could not be finished (a full disk) is served as it stands: every
        // complete chunk reads, with a lenient reader.
        path = state.jobs.store().partial(&job.id);
        if !tokio::fs::try_exists(&path).await.unwrap_or(false) {
            return Err(ApiError::NotFound(format!(
                "job {} has no recording",
                job.id
            )));
        }
    }
    let response = ServeFile::new(&path)
        .oneshot(request)
        .await
        .map_err(ApiError::internal)?;
    let mut response = response.map(Body::new);
    if response.status().is_success() {
        let headers = response.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(MCAP));
        let disposition = format!("attachment; filename=\"{}.mcap\"", job.id);
        if let Ok(value) = HeaderValue::from_str(&disposition) {
            headers.insert(header::CONTENT_DISPOSITION, value);
        }
    }
    Ok(response)
}
