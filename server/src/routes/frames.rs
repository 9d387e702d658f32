//! A job's frames: `GET /v1/jobs/{id}/frames` (the list) and `GET /v1/jobs/{id}/frames/{k}`
//! (one frame in the binary format of [`crate::frames::format`]). A running job's fluid frames
//! are listed from its hub, its newest is served from memory, earlier ones from its
//! `.partial` as far as it is flushed; a finished job's from its recording, read up to the
//! frame asked for.

use std::time::{Duration, Instant};

use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::{Deserialize, Serialize};
use sph_proto::FrameRecord;
use sph_runner::recorder::{final_path, RecordError, FLUSH_INTERVAL};

use super::{blocking, heavy_read, job_id};
use crate::error::ApiError;
use crate::frames::{self, Field, Found, FrameKind, Precision, Source, Wanted, SPH_FRAME};
use crate::jobs::Job;
use crate::state::AppState;

/// How long a fetch of a running job's frame that is recorded but not yet flushed waits for
/// the recorder's next flush.
pub(super) const FLUSH_WAIT: Duration = FLUSH_INTERVAL.saturating_add(Duration::from_secs(3));
pub(super) const FLUSH_POLL: Duration = Duration::from_millis(200);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListParams {
    kind: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameParams {
    fields: Option<String>,
    precision: Option<String>,
    kind: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct FrameList {
    dimension: u8,
    fields: Vec<&'static str>,
    /// False while the job runs: the list holds the frames readable so far.
    complete: bool,
    frames: Vec<FrameRecord>,
}

fn query<T>(params: Result<Query<T>, QueryRejection>) -> Result<T, ApiError> {
    params
        .map(|Query(p)| p)
        .map_err(|e| ApiError::BadRequest(e.body_text()))
}

fn kind(name: Option<&str>) -> Result<FrameKind, ApiError> {
    let name = name.unwrap_or("fluid");
    FrameKind::from_name(name).ok_or_else(|| {
        ApiError::BadRequest(format!("kind must be fluid or boundary, not {name:?}"))
    })
}

fn precision(name: Option<&str>) -> Result<Precision, ApiError> {
    let name = name.unwrap_or("f32");
    Precision::from_name(name)
        .ok_or_else(|| ApiError::BadRequest(format!("precision must be f32 or f64, not {name:?}")))
}

/// The fields asked for, in order: every recorded one by default.
fn fields(list: Option<&str>) -> Result<Vec<Field>, ApiError> {
    let Some(list) = list else {
        return Ok(Field::RECORDED.to_vec());
    };
    let mut fields = Vec::new();
    for name in list.split(',') {
        let field = Field::from_name(name).ok_or_else(|| {
            let known: Vec<&str> = Field::ALL.iter().map(|f| f.name()).collect();
            ApiError::BadRequest(format!(
                "fields: unknown field {name:?} (known: {})",
                known.join(", ")
            ))
        })?;
        if fields.contains(&field) {
            return Err(ApiError::BadRequest(format!(
                "fields: {name} is named twice"
            )));
        }
        fields.push(field);
    }
    Ok(fields)
}

fn wanted(k: &str) -> Result<Wanted, ApiError> {
    if k == "latest" {
        return Ok(Wanted::Last);
    }
    k.parse().map(Wanted::Index).map_err(|_| {
        ApiError::BadRequest(format!(
            "the frame must be an index from the list or `latest`, not {k:?}"
        ))
    })
}

/// The dimension of the job's case (from its `case.json`).
async fn dimension(state: &AppState, job: &Job) -> Result<u8, ApiError> {
    #[derive(Deserialize)]
    struct Dimension {
        dimension: u8,
    }
    let path = state.jobs.store().case(&job.id);
    blocking(move || {
        let text = std::fs::read(&path).map_err(ApiError::internal)?;
        let case: Dimension = serde_json::from_slice(&text).map_err(ApiError::internal)?;
        Ok(case.dimension)
    })
    .await
}

/// The recording to read: a running job's `.partial` (or its final file, once renamed), a
/// finished job's recording (or the `.partial` a full disk left); `None` when the job never
/// ran; 404 when a job that ran has none.
fn source(state: &AppState, job: &Job, running: bool) -> Result<Option<Source>, ApiError> {
    let store = state.jobs.store();
    let (recording, partial) = (store.recording(&job.id), store.partial(&job.id));
    let found = if running {
        [(partial, true), (recording, true)]
    } else {
        [(recording, false), (partial, true)]
    }
    .into_iter()
    .find(|(path, _)| path.exists());
    match found {
        Some((path, lenient)) => Ok(Some(Source { path, lenient })),
        None if running || job.info().started.is_none() => Ok(None),
        None => Err(ApiError::NotFound(format!(
            "job {} has no recording",
            job.id
        ))),
    }
}

fn unreadable(id: &str, e: RecordError) -> ApiError {
    ApiError::Conflict(format!("the recording of job {id} is unreadable: {e}"))
}

fn no_frame(id: &str, k: u64, count: u64) -> ApiError {
    ApiError::NotFound(format!(
        "job {id} has {count} frames of that kind: there is no frame {k}"
    ))
}

/// `GET /v1/jobs/{id}/frames?kind=fluid|boundary`.
pub async fn list(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<ListParams>, QueryRejection>,
) -> Result<Json<FrameList>, ApiError> {
    let kind = kind(query(params)?.kind.as_deref())?;
    let job = state.job(&job_id(id)?).await?;
    let dimension = dimension(&state, &job).await?;
    let hub = job.hub();
    // Every frame is published before the terminal status, which the info has first.
    let complete = hub.as_ref().is_none_or(|h| h.is_finished()) || job.status().is_terminal();
    let answer = |frames| {
        Json(FrameList {
            dimension,
            fields: Field::RECORDED.iter().map(|f| f.name()).collect(),
            complete,
            frames,
        })
    };
    if let (Some(hub), FrameKind::Fluid) = (&hub, kind) {
        return Ok(answer(hub.frame_records()));
    }
    let Some(source) = source(&state, &job, hub.is_some())? else {
        return Ok(answer(Vec::new()));
    };
    let permit = heavy_read(&state)?;
    let id = job.id.clone();
    let frames = blocking(move || {
        let _permit = permit;
        frames::list(&source, kind).map_err(|e| unreadable(&id, e))
    })
    .await?;
    Ok(answer(frames))
}

/// `GET /v1/jobs/{id}/frames/{k}?fields=x,y,rho&precision=f32|f64&kind=fluid|boundary`.
pub async fn frame(
    State(state): State<AppState>,
    Path((id, k)): Path<(String, String)>,
    params: Result<Query<FrameParams>, QueryRejection>,
) -> Result<Response, ApiError> {
    let params = query(params)?;
    let kind = kind(params.kind.as_deref())?;
    let fields = fields(params.fields.as_deref())?;
    let precision = precision(params.precision.as_deref())?;
    let wanted = wanted(&k)?;
    let job = state.job(&job_id(id)?).await?;
    let dimension = dimension(&state, &job).await?;
    let hub = job.hub();
    let permit = heavy_read(&state)?;
    let encode = move |index, frame: &sph_engine::Frame| {
        frames::encode(frame, index, dimension, &fields, precision)
    };
    // A running job's fluid frames: the newest from memory, the others (which the hub
    // counted, so the recording has or will have within a flush) from the file.
    let mut recorded = None;
    if let (Some(hub), FrameKind::Fluid) = (&hub, kind) {
        let (count, newest) = hub.newest_frame();
        let newest = newest.filter(|n| match wanted {
            Wanted::Last => true,
            Wanted::Index(k) => n.record.index == k,
        });
        if let Some(newest) = newest {
            let body = blocking(move || {
                let _permit = permit;
                Ok(encode(newest.record.index, &newest.frame))
            })
            .await?;
            return Ok(frame_response(body));
        }
        match wanted {
            Wanted::Index(k) if k >= count => {
                return Err(no_frame(&job.id, k, count));
            }
            Wanted::Index(_) => recorded = Some(count),
            Wanted::Last => {}
        }
    }
    let Some(source) = source(&state, &job, hub.is_some())? else {
        return Err(ApiError::NotFound(format!("job {} has no frames", job.id)));
    };
    let id = job.id.clone();
    let body = blocking(move || {
        let _permit = permit;
        let found = match recorded {
            Some(_) => find_flushed(source, kind, wanted),
            None => frames::find(&source, kind, wanted),
        };
        match found.map_err(|e| unreadable(&id, e))? {
            Found::Frame { index, frame } => Ok(encode(index, &frame)),
            Found::Missing { count } => match wanted {
                Wanted::Index(k) => Err(no_frame(&id, k, recorded.unwrap_or(count))),
                Wanted::Last => Err(ApiError::NotFound(format!("job {id} has no frames"))),
            },
        }
    })
    .await?;
    Ok(frame_response(body))
}

/// A frame that the hub counted but the `.partial` may not hold yet: read again until the
/// recorder's next flush has had time to write it out.
fn find_flushed(mut source: Source, kind: FrameKind, wanted: Wanted) -> Result<Found, RecordError> {
    let deadline = Instant::now() + FLUSH_WAIT;
    loop {
        if !source.path.exists() {
            // The job ended meanwhile: its `.partial` was renamed to the final name.
            if let Some(path) = final_path(&source.path) {
                source.path = path;
            }
        }
        let found = match frames::find(&source, kind, wanted) {
            // Renamed between the look and the opening: try again under the final name.
            Err(_) if !source.path.exists() && Instant::now() < deadline => None,
            found => Some(found?),
        };
        match found {
            Some(found @ Found::Frame { .. }) => return Ok(found),
            Some(found) if Instant::now() >= deadline => return Ok(found),
            _ => std::thread::sleep(FLUSH_POLL),
        }
    }
}

fn frame_response(body: Vec<u8>) -> Response {
    ([(header::CONTENT_TYPE, SPH_FRAME)], body).into_response()
}
