//! A job's data: its diagnostics as NDJSON and its MCAP recording (with Range support).

use axum::body::{Body, Bytes};
use axum::extract::{Path, Request, State};
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use tower::ServiceExt;
use tower_http::services::ServeFile;

use tokio::sync::mpsc;

use super::{blocking, heavy_read, job_id};
use crate::error::ApiError;
use crate::jobs::Job;
use crate::state::AppState;
use crate::stream::{reader, Event, Item, Kind, Start};

pub const NDJSON: &str = "application/x-ndjson";
pub const MCAP: &str = "application/x-mcap";

/// The one foreign origin that may read a recording from a page: Foxglove's web app, which the
/// dashboard's "open in Foxglove" link sends there (it fetches the file by ranges). Reads still
/// need the token when the server has one (`--public-read` opens them).
pub const FOXGLOVE_ORIGIN: &str = "https://app.foxglove.dev";

/// `GET /v1/jobs/{id}/diagnostics`: every step's diagnostics message so far, one per line
/// (the stream's `diagnostics` messages, `type` included), streamed: a running job's from the
/// hub's tail, or from its `.partial` recording and then the tail; a finished job's from its
/// recording, each message as recorded. A job that never ran has none (an empty body); 404
/// when the recording of a job that ran is missing; 409 when it is unreadable from its first
/// record; when it becomes unreadable later, the body stops after the last readable step with
/// an error (the transfer is cut short, so it cannot pass for a complete answer). A client that
/// takes nothing for [`reader::STALL_TIMEOUT`] loses its read (and its slot) the same way.
pub async fn diagnostics(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let job = state.job(&job_id(id)?).await?;
    let store = state.jobs.store();
    let mut events = match job.hub().map(|hub| (hub.subscribe(), hub)) {
        Some((Start::Memory(subscription), _)) => {
            let mut body = Vec::new();
            for item in &subscription.history {
                push_line(&mut body, item);
            }
            return Ok(ndjson(Body::from(body)));
        }
        Some((Start::Recording { .. }, hub)) => {
            let permit = heavy_read(&state)?;
            reader::catch_up(
                hub,
                store.partial(&job.id),
                store.recording(&job.id),
                0,
                Some(reader::STALL_TIMEOUT),
                permit,
            )
        }
        None => {
            let permit = heavy_read(&state)?;
            match open_recording(&state, &job).await? {
                Some(file) => reader::finished(file, true, Some(reader::STALL_TIMEOUT), permit),
                None => return Ok(ndjson(Body::empty())),
            }
        }
    };
    let first = events.recv().await;
    if let Some(Event::Unreadable(reason)) = &first {
        return Err(ApiError::Conflict(format!(
            "the recording of job {} is unreadable: {reason}",
            job.id
        )));
    }
    let lines = futures_util::stream::unfold(Lines::Reading { first, events }, Lines::next);
    Ok(ndjson(Body::from_stream(lines)))
}

/// The finished job's recording, `None` when the job never ran (so has none); 404 when a
/// job that ran has lost it.
pub(super) async fn open_recording(
    state: &AppState,
    job: &Job,
) -> Result<Option<std::fs::File>, ApiError> {
    let path = state.jobs.store().recording(&job.id);
    let opened = blocking(move || Ok(std::fs::File::open(path))).await?;
    match opened {
        Ok(file) => Ok(Some(file)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if job.info().started.is_none() {
                Ok(None)
            } else {
                Err(ApiError::NotFound(format!(
                    "job {} has no recording: its recording.mcap is missing",
                    job.id
                )))
            }
        }
        Err(e) => Err(ApiError::Conflict(format!(
            "the recording of job {} cannot be opened: {e}",
            job.id
        ))),
    }
}

fn ndjson(body: Body) -> Response {
    ([(header::CONTENT_TYPE, NDJSON)], body).into_response()
}

fn push_line(body: &mut Vec<u8>, item: &Item) {
    if matches!(item.kind, Kind::Diagnostics { .. }) {
        body.extend_from_slice(item.text.as_str().as_bytes());
        body.push(b'\n');
    }
}

fn unreadable(reason: &str) -> std::io::Error {
    std::io::Error::other(format!("recording unreadable: {reason}"))
}

/// Bytes handed to the connection at once.
const BATCH: usize = 64 * 1024;

/// The NDJSON body: batches of lines from a reader's events.
enum Lines {
    Reading {
        first: Option<Event>,
        events: mpsc::Receiver<Event>,
    },
    /// The recording became unreadable after the lines already sent.
    Failed(String),
    Done,
}

impl Lines {
    async fn next(self) -> Option<(std::io::Result<Bytes>, Lines)> {
        let (mut pending, mut events) = match self {
            Lines::Reading { first, events } => (first, events),
            Lines::Failed(reason) => return Some((Err(unreadable(&reason)), Lines::Done)),
            Lines::Done => return None,
        };
        let mut body = Vec::with_capacity(BATCH + 1024);
        let mut after = None;
        while body.len() < BATCH {
            let event = match pending.take() {
                Some(event) => Some(event),
                None if body.is_empty() => events.recv().await,
                None => match events.try_recv() {
                    Ok(event) => Some(event),
                    // Nothing more ready: send what there is.
                    Err(_) => break,
                },
            };
            match event {
                Some(Event::Item(timed)) => push_line(&mut body, &timed.item),
                Some(Event::Resume {
                    skipped,
                    subscription,
                    ..
                }) => {
                    if skipped > 0 {
                        tracing::warn!(skipped, "steps neither in the recording nor in memory");
                    }
                    for item in &subscription.history {
                        push_line(&mut body, item);
                    }
                    after = Some(Lines::Done);
                    break;
                }
                Some(Event::Unreadable(reason)) => {
                    after = Some(Lines::Failed(reason));
                    break;
                }
                Some(Event::End) => {
                    after = Some(Lines::Done);
                    break;
                }
                // The reader gave up on a client that stopped reading.
                None => {
                    after = Some(Lines::Failed(
                        "the read was given up (a client that stopped reading)".into(),
                    ));
                    break;
                }
            }
        }
        let next = after.unwrap_or(Lines::Reading {
            first: None,
            events,
        });
        if body.is_empty() {
            return match next {
                Lines::Failed(reason) => Some((Err(unreadable(&reason)), Lines::Done)),
                _ => None,
            };
        }
        Some((Ok(Bytes::from(body)), next))
    }
}

/// `GET /v1/jobs/{id}/recording`: the finished job's MCAP file; 409 while it is being written.
pub async fn recording(
    State(state): State<AppState>,
    Path(id): Path<String>,
    request: Request,
) -> Result<Response, ApiError> {
    let job = state.job(&job_id(id)?).await?;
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
        headers.insert(
            header::ACCESS_CONTROL_ALLOW_ORIGIN,
            HeaderValue::from_static(FOXGLOVE_ORIGIN),
        );
        headers.insert(
            header::ACCESS_CONTROL_EXPOSE_HEADERS,
            HeaderValue::from_static("Accept-Ranges, Content-Length, Content-Range"),
        );
        let disposition = format!("attachment; filename=\"{}.mcap\"", job.id);
        if let Ok(value) = HeaderValue::from_str(&disposition) {
            headers.insert(header::CONTENT_DISPOSITION, value);
        }
    }
    Ok(response)
}
