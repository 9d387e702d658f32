//! Submitting, listing, inspecting, cancelling and deleting jobs.

use std::time::Duration;

use axum::body::Body;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use futures_util::StreamExt;
use serde::Deserialize;
use sph_proto::{JobInfo, JobList};

use super::{blocking, job_id};
use crate::error::ApiError;
use crate::ids;
use crate::state::AppState;

/// Jobs per page unless `?limit=` says otherwise, and the most a page may hold.
const DEFAULT_PAGE: usize = 50;
const MAX_PAGE: usize = 1000;

/// `POST /v1/jobs`: 202 with `Location` and the queued job. The body is the case JSON, or a
/// multipart upload of it beside its geometry files (`case_upload.rs`).
pub async fn submit(
    State(state): State<AppState>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    // Room for the geometry on top of the case: base64 takes 4 bytes for 3.
    let geometry_room = usize::try_from(state.max_geometry_bytes.saturating_mul(4) / 3 + 4096)
        .unwrap_or(usize::MAX);
    let limit = state.max_body.saturating_add(geometry_room);
    let body = read_body(&headers, body, limit, state.body_timeout).await?;
    let text =
        super::case_upload::case_text(&headers, body, state.max_body, state.max_geometry_bytes)
            .await?;
    let info = match &state.cluster {
        Some(cluster) => cluster.submit(text).await?,
        None => {
            let jobs = state.jobs.clone();
            blocking(move || jobs.submit(text)).await?
        }
    };
    let location = format!("/v1/jobs/{}", info.id);
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, location)],
        Json(info),
    )
        .into_response())
}

/// The whole body, at most `limit` bytes (413 beyond, at once when `Content-Length` says so),
/// arriving within `timeout` (408 after: a client that declares a body and sends less does
/// not hold the connection).
async fn read_body(
    headers: &HeaderMap,
    body: Body,
    limit: usize,
    timeout: Duration,
) -> Result<Vec<u8>, ApiError> {
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit as u64) {
        return Err(ApiError::PayloadTooLarge { limit });
    }
    let deadline = tokio::time::Instant::now() + timeout;
    let mut stream = body.into_data_stream();
    let mut out = Vec::with_capacity(declared.map_or(0, |n| n as usize));
    loop {
        match tokio::time::timeout_at(deadline, stream.next()).await {
            Err(_) => {
                return Err(ApiError::RequestTimeout(format!(
                    "the request body did not arrive within {} s ({} of {} bytes received)",
                    timeout.as_secs(),
                    out.len(),
                    declared.map_or_else(|| "?".to_string(), |n| n.to_string())
                )))
            }
            Ok(None) => return Ok(out),
            Ok(Some(Err(e))) => {
                return Err(ApiError::BadRequest(format!(
                    "the request body could not be read: {e}"
                )))
            }
            Ok(Some(Ok(chunk))) => {
                if out.len() + chunk.len() > limit {
                    return Err(ApiError::PayloadTooLarge { limit });
                }
                out.extend_from_slice(&chunk);
            }
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListParams {
    limit: Option<usize>,
    cursor: Option<String>,
}

/// `GET /v1/jobs?limit=&cursor=`: newest first; `next_cursor` fetches the next page.
pub async fn list(
    State(state): State<AppState>,
    params: Result<Query<ListParams>, QueryRejection>,
) -> Result<Json<JobList>, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let limit = params.limit.unwrap_or(DEFAULT_PAGE);
    if !(1..=MAX_PAGE).contains(&limit) {
        return Err(ApiError::BadRequest(format!(
            "limit must be in 1..={MAX_PAGE}, not {limit}"
        )));
    }
    if let Some(cursor) = params.cursor.as_deref().filter(|c| !ids::is_valid(c)) {
        return Err(ApiError::BadRequest(format!("{cursor:?} is not a cursor")));
    }
    match &state.cluster {
        Some(cluster) => Ok(Json(cluster.list(limit, params.cursor.as_deref()).await?)),
        None => Ok(Json(state.jobs.list(limit, params.cursor.as_deref()))),
    }
}

/// `GET /v1/jobs/{id}`.
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<JobInfo>, ApiError> {
    let id = job_id(id)?;
    match &state.cluster {
        Some(cluster) => Ok(Json(cluster.info(&id).await?)),
        None => Ok(Json(state.jobs.get(&id)?.info())),
    }
}

/// `POST /v1/jobs/{id}/cancel`: 202; 409 when the job has already finished.
pub async fn cancel(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<(StatusCode, Json<JobInfo>), ApiError> {
    let id = job_id(id)?;
    let info = match &state.cluster {
        Some(cluster) => cluster.cancel(&id).await?,
        None => blocking(move || state.jobs.cancel(&id)).await?,
    };
    Ok((StatusCode::ACCEPTED, Json(info)))
}

/// `POST /v1/jobs/{id}/continue` with `{"end": T}`: 202 and the job, queued again to run on
/// from its newest checkpoint (docs/checkpoints.md).
pub async fn continue_job(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
    body: Body,
) -> Result<(StatusCode, Json<JobInfo>), ApiError> {
    let id = job_id(id)?;
    if state.cluster.is_some() {
        return Err(ApiError::Status {
            status: StatusCode::NOT_IMPLEMENTED,
            detail: "continuing a finished job runs on a standalone server only, not yet in \
                     cluster mode"
                .into(),
        });
    }
    let body = read_body(&headers, body, state.max_body, state.body_timeout).await?;
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct ContinueBody {
        end: Option<f64>,
    }
    let parsed: ContinueBody = if body.iter().all(u8::is_ascii_whitespace) {
        ContinueBody { end: None }
    } else {
        serde_json::from_slice(&body)
            .map_err(|e| ApiError::BadRequest(format!("the body must be {{\"end\": T}}: {e}")))?
    };
    let jobs = state.jobs.clone();
    let info = blocking(move || jobs.continue_job(&id, parsed.end)).await?;
    Ok((StatusCode::ACCEPTED, Json(info)))
}

/// `DELETE /v1/jobs/{id}`: 204; 409 while the job is queued or running (cancel it first).
pub async fn delete(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    let id = job_id(id)?;
    match &state.cluster {
        Some(cluster) => cluster.delete(&id).await?,
        None => blocking(move || state.jobs.delete(&id)).await?,
    }
    Ok(StatusCode::NO_CONTENT)
}
