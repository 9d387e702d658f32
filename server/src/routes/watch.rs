//! WebSockets: `/stream` (a job's messages from step 0, then live) and `/replay` (a finished
//! job's recording, paced by simulation time).

use axum::extract::rejection::QueryRejection;
use axum::extract::ws::{rejection::WebSocketUpgradeRejection, WebSocketUpgrade};
use axum::extract::{Path, Query, State};
use axum::response::Response;
use serde::Deserialize;
use sph_proto::{JobInfo, StatusRecord, StreamMessage};

use super::{blocking, job_id};
use crate::error::ApiError;
use crate::recorded;
use crate::state::AppState;
use crate::stream::{send_live, send_recorded, Item, Timed};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StreamParams {
    /// Only diagnostics whose step is a multiple of this (and the last one). Default 1.
    every: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayParams {
    /// Simulation seconds per wall-clock second; 0 sends as fast as possible. Default 1.
    speed: Option<f64>,
    every: Option<u64>,
}

fn every(every: Option<u64>) -> Result<u64, ApiError> {
    match every.unwrap_or(1) {
        0 => Err(ApiError::BadRequest("every must be at least 1".into())),
        n => Ok(n),
    }
}

fn upgrade(
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Result<WebSocketUpgrade, ApiError> {
    // `sph.v1` is answered when offered (a browser offering `bearer.TOKEN` must get one of its
    // protocols back; see auth.rs).
    ws.map(|ws| ws.protocols([crate::auth::SUBPROTOCOL]))
        .map_err(|e| ApiError::BadRequest(format!("a WebSocket is needed here: {}", e.body_text())))
}

/// `GET /v1/jobs/{id}/stream?every=N`.
pub async fn stream(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<StreamParams>, QueryRejection>,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let every = every(params.every)?;
    let job = state.jobs.get(&job_id(id)?)?;
    let ws = upgrade(ws)?;
    if let Some(hub) = job.hub() {
        let subscription = hub.subscribe();
        return Ok(ws.on_upgrade(move |socket| send_live(socket, subscription, every)));
    }
    // Finished (possibly before a restart): serve the recording, or at least the final status.
    let info = job.info();
    let path = state.jobs.store().recording(&job.id);
    let messages = blocking(move || {
        let recorded = if path.exists() {
            recorded::messages(&path)
                .inspect_err(|e| tracing::warn!(error = format!("{e:#}"), "unreadable recording"))
                .ok()
        } else {
            None
        };
        Ok(recorded
            .filter(|m| m.last().is_some_and(|m| m.item.is_terminal()))
            .unwrap_or_else(|| vec![final_status(&info)]))
    })
    .await?;
    Ok(ws.on_upgrade(move |socket| send_recorded(socket, messages, 0.0, every)))
}

/// `GET /v1/jobs/{id}/replay?speed=X&every=N`: 409 unless the job has finished, 404 when it
/// has no recording.
pub async fn replay(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<ReplayParams>, QueryRejection>,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let every = every(params.every)?;
    let speed = params.speed.unwrap_or(1.0);
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(ApiError::BadRequest(format!(
            "speed must be finite and ≥ 0, not {speed}"
        )));
    }
    let job = state.jobs.get(&job_id(id)?)?;
    let ws = upgrade(ws)?;
    let status = job.status();
    if !status.is_terminal() {
        return Err(ApiError::Conflict(format!(
            "job {} is {}: only a finished job replays",
            job.id,
            status.as_str()
        )));
    }
    let path = state.jobs.store().recording(&job.id);
    let id = job.id.clone();
    let messages = blocking(move || {
        if !path.exists() {
            return Err(ApiError::NotFound(format!("job {id} has no recording")));
        }
        recorded::messages(&path).map_err(ApiError::Internal)
    })
    .await?;
    Ok(ws.on_upgrade(move |socket| send_recorded(socket, messages, speed, every)))
}

/// The terminal status of a job, as its stream's last message.
fn final_status(info: &JobInfo) -> Timed {
    let status = StreamMessage::Status(StatusRecord {
        status: info.status,
        step: info.step,
        t: info.t,
        error: info.error.clone(),
    });
    Timed {
        t: info.t,
        item: Item::new(&status),
    }
}
