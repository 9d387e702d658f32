//! WebSockets: `/stream` (a job's messages from step 0, or from `from_step`, then live) and
//! `/replay` (a finished job's recording, paced by simulation time).

use axum::extract::rejection::QueryRejection;
use axum::extract::ws::{rejection::WebSocketUpgradeRejection, WebSocketUpgrade};
use axum::extract::{Path, Query, State};
use axum::response::Response;
use serde::Deserialize;
use sph_proto::{JobInfo, StatusRecord, StreamMessage};

use super::data::open_recording;
use super::{heavy_read, job_id};
use crate::error::ApiError;
use crate::state::AppState;
use crate::stream::{
    reader, send_followed, send_live, send_recorded, Decimator, Event, Item, Live, Start, Timed,
};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StreamParams {
    /// Only diagnostics whose step is a multiple of this (and the last one). Default 1.
    every: Option<u64>,
    /// No diagnostics of an earlier step (a watcher reconnecting after the last step it saw);
    /// the statuses are sent all the same. Default 0.
    from_step: Option<u64>,
    /// A `frame` message for each fluid frame recorded. Default false.
    frames: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayParams {
    /// Simulation seconds per wall-clock second; 0 sends as fast as possible. Default 1.
    speed: Option<f64>,
    every: Option<u64>,
    /// A `frame` message for each fluid frame the replay passes. Default false.
    frames: Option<bool>,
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

/// `GET /v1/jobs/{id}/stream?every=N&from_step=K&frames=true`. A non-integer or negative parameter is
/// refused by the query's parsing (400, naming it).
pub async fn stream(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<StreamParams>, QueryRejection>,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let every = every(params.every)?;
    let from_step = params.from_step.unwrap_or(0);
    let frames = params.frames.unwrap_or(false);
    let decimator = Decimator::new(every, from_step).with_frames(frames);
    if let Some(cluster) = &state.cluster {
        // Any node's job, from the cluster's events (frame messages are the owner's only).
        let id = job_id(id)?;
        cluster.info(&id).await?;
        let ws = upgrade(ws)?;
        let events = cluster.events(&id).await.map_err(ApiError::Internal)?;
        return Ok(ws.on_upgrade(move |socket| send_followed(socket, events, decimator)));
    }
    let job = state.job(&job_id(id)?).await?;
    let ws = upgrade(ws)?;
    if let Some(hub) = job.hub() {
        let start = match hub.subscribe() {
            Start::Memory(subscription) => Live::Memory(subscription),
            Start::Recording { head } => {
                let store = state.jobs.store();
                let permit = heavy_read(&state)?;
                // The socket itself drops a watcher that stops reading.
                let events = reader::catch_up(
                    hub,
                    store.partial(&job.id),
                    store.recording(&job.id),
                    from_step,
                    None,
                    permit,
                );
                Live::Recording { head, events }
            }
        };
        return Ok(ws.on_upgrade(move |socket| send_live(socket, start, decimator)));
    }
    // Finished (possibly before a restart): serve the recording, or at least the final status.
    let last = final_status(&job.info());
    let events = match open_recording(&state, &job).await {
        Ok(Some(_)) if frames => {
            reader::finished_with_frames(state.jobs.store().recording(&job.id), heavy_read(&state)?)
        }
        Ok(Some(file)) => reader::finished(file, false, None, heavy_read(&state)?),
        Ok(None) | Err(_) => tokio::sync::mpsc::channel(1).1,
    };
    Ok(ws.on_upgrade(move |socket| send_recorded(socket, None, events, 0.0, decimator, last)))
}

/// `GET /v1/jobs/{id}/replay?speed=X&every=N&frames=true`: 409 unless the job has finished, 404 when it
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
    let job = state.job(&job_id(id)?).await?;
    let ws = upgrade(ws)?;
    let status = job.status();
    if !status.is_terminal() {
        return Err(ApiError::Conflict(format!(
            "job {} is {}: only a finished job replays",
            job.id,
            status.as_str()
        )));
    }
    let permit = heavy_read(&state)?;
    let Some(file) = open_recording(&state, &job).await? else {
        return Err(ApiError::NotFound(format!(
            "job {} has no recording",
            job.id
        )));
    };
    let frames = params.frames.unwrap_or(false);
    let mut events = if frames {
        reader::finished_with_frames(state.jobs.store().recording(&job.id), permit)
    } else {
        reader::finished(file, false, None, permit)
    };
    // Nothing to replay from a file unreadable from its first record.
    let first = match events.recv().await {
        Some(Event::Unreadable(reason)) => {
            return Err(ApiError::Conflict(format!(
                "the recording of job {} is unreadable: {reason}",
                job.id
            )))
        }
        first => first,
    };
    let last = final_status(&job.info());
    let decimator = Decimator::new(every, 0).with_frames(frames);
    Ok(ws.on_upgrade(move |socket| send_recorded(socket, first, events, speed, decimator, last)))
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
