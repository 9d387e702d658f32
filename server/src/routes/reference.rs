//! `GET /v1/jobs/{id}/reference?frame=k|latest`: the panels comparing a recorded frame of a job
//! with the reference its case declares, and the norms of the run up to that frame — the
//! panels `sph plot` draws, computed by the same code
//! ([`sph_runner::reference::panels`]).
//!
//! The recording is streamed up to the frame: of the frames before it only the sample each
//! reference's panels need is kept (one value, or a few dozen slab means), so a read costs
//! O(frame) memory. A running job's `.partial` is read leniently, as far as it is flushed; its
//! newest frame, which the hub holds, is taken from memory, and a frame the hub counted but the
//! file does not hold yet is waited for until the recorder's next flush (as `/frames` does).

use std::ops::ControlFlow;
use std::path::Path as FilePath;

use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::Json;
use serde::Deserialize;
use sph_engine::Frame;
use sph_proto::Limits;
use sph_runner::recorder::RecordError;
use sph_runner::recording::{for_each_message, for_each_message_lenient, Message, Tail};
use sph_runner::reference::panels::ReferencePanels;
use sph_runner::reference::CaseReference;

use super::frames::{FLUSH_POLL, FLUSH_WAIT};
use super::{blocking, heavy_read, job_id};
use crate::error::ApiError;
use crate::state::AppState;
use crate::stream::Newest;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceParams {
    /// A frame index (from `/frames`), or `latest` (the default).
    frame: Option<String>,
}

/// The frame asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Wanted {
    Index(usize),
    Latest,
}

impl Wanted {
    fn parse(frame: Option<&str>) -> Result<Self, ApiError> {
        match frame {
            None | Some("latest") => Ok(Wanted::Latest),
            Some(k) => k.parse().map(Wanted::Index).map_err(|_| {
                ApiError::BadRequest(format!(
                    "frame must be a frame index (0, 1, …) or `latest`, not {k:?}"
                ))
            }),
        }
    }
}

/// `GET /v1/jobs/{id}/reference?frame=k|latest` (default latest): 200 with the
/// [`ReferencePanels`] JSON; 404 when the case declares no reference (or one it cannot be
/// measured against), when the frame is not (yet) recorded, or when the recording of a job
/// that ran is missing; 409 when the recording cannot be read up to the frame.
pub async fn reference(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<ReferenceParams>, QueryRejection>,
) -> Result<Json<ReferencePanels>, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let wanted = Wanted::parse(params.frame.as_deref())?;
    let job = state.job(&job_id(id)?).await?;
    let store = state.jobs.store().clone();
    let (id, case_path) = (job.id.clone(), store.case(&job.id));
    let reference = blocking(move || case_reference(&id, &case_path)).await?;
    // A running job's frames are in its `.partial` (renamed when it ends); a finished one's in
    // its recording, or in the `.partial` it could not finish (a full disk).
    let (partial, recording) = (store.partial(&job.id), store.recording(&job.id));
    let sources = if job.status().is_terminal() {
        vec![(recording, Read::Strict), (partial, Read::Lenient)]
    } else {
        vec![(partial, Read::Lenient), (recording, Read::Strict)]
    };
    let ran = job.info().started.is_some();
    // A running job: the frames its hub counted (recorded, so in the `.partial` within a
    // flush), its newest one in memory, and `latest` as the newest counted.
    let (counted, newest) = job.hub().map_or((None, None), |hub| {
        let (count, newest) = hub.newest_frame();
        (Some(count), newest)
    });
    let wanted = match (wanted, counted) {
        (Wanted::Latest, Some(count)) if count > 0 => Wanted::Index(count as usize - 1),
        _ => wanted,
    };
    let awaited =
        matches!((wanted, counted), (Wanted::Index(k), Some(count)) if (k as u64) < count);
    let permit = heavy_read(&state)?;
    let id = job.id.clone();
    let panels = blocking(move || {
        let _permit = permit;
        let deadline = std::time::Instant::now() + FLUSH_WAIT;
        let found = loop {
            let found = sources.iter().find_map(|(path, read)| {
                read_up_to(&reference, path, *read, wanted, newest.as_ref()).transpose()
            });
            let missing = matches!(found, None | Some(Ok(None)));
            if !(missing && awaited && std::time::Instant::now() < deadline) {
                break found;
            }
            std::thread::sleep(FLUSH_POLL);
        };
        match found {
            Some(Ok(Some(panels))) => Ok(panels),
            Some(Ok(None)) => Err(no_frame(&id, wanted)),
            Some(Err(reason)) => Err(ApiError::Conflict(format!(
                "the recording of job {id} is unreadable: {reason}"
            ))),
            None if ran => Err(ApiError::NotFound(format!(
                "job {id} has no recording: its recording.mcap is missing"
            ))),
            None => Err(ApiError::NotFound(format!(
                "job {id} has not recorded a frame yet"
            ))),
        }
    })
    .await?;
    Ok(Json(panels))
}

/// The reference of the job's case, built; 404 when it declares none or one that cannot be
/// had, 409 when the case cannot be read back.
fn case_reference(id: &str, path: &FilePath) -> Result<CaseReference, ApiError> {
    let json = std::fs::read_to_string(path)
        .map_err(|e| ApiError::Conflict(format!("the case of job {id} cannot be read: {e}")))?;
    // It was validated against the server's limits when submitted; they do not bear on it now.
    let unlimited = Limits {
        max_particles: usize::MAX,
        max_steps: u64::MAX,
        max_frames: u64::MAX,
    };
    let case = sph_proto::parse_case(&json, &unlimited)
        .map_err(|e| ApiError::Conflict(format!("the case of job {id} cannot be parsed: {e}")))?;
    if case.reference.is_none() {
        return Err(ApiError::NotFound(format!(
            "the case of job {id} declares no reference"
        )));
    }
    match CaseReference::from_case(&case) {
        Ok(Some(reference)) => Ok(reference),
        Ok(None) => Err(ApiError::NotFound(format!(
            "the case of job {id} lacks what its reference needs to measure it against"
        ))),
        Err(e) => Err(ApiError::NotFound(format!(
            "the reference of job {id}'s case cannot be had: {e}"
        ))),
    }
}

/// How a recording is read: a finished one whole (an error is an error), a `.partial` up to
/// its first unreadable record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Read {
    Strict,
    Lenient,
}

/// The panels of the wanted frame of the recording at `path` (the frame itself from `newest`,
/// a running job's newest frame in memory, when the file holds every frame before it but not
/// it): `Ok(None)` when the file does not exist, `Ok(Some(None))` when it has no such frame,
/// `Err` with the reason when it cannot be read up to it.
fn read_up_to(
    reference: &CaseReference,
    path: &FilePath,
    read: Read,
    wanted: Wanted,
    newest: Option<&Newest>,
) -> Result<Option<Option<ReferencePanels>>, String> {
    let mut tracker = reference.panel_tracker();
    let mut last: Option<Frame> = None;
    let each = |_log_time: u64, message: Message| {
        if let Message::Particles(frame) = message {
            tracker.observe(&frame);
            last = Some(frame);
            if matches!(wanted, Wanted::Index(k) if tracker.frames() > k) {
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    };
    let tail = match read {
        Read::Strict => for_each_message(path, each),
        Read::Lenient => for_each_message_lenient(path, each),
    };
    match tail {
        Err(RecordError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e.to_string()),
        Ok(Tail::Complete | Tail::Stopped | Tail::Truncated { .. }) => {}
    }
    let reached = match wanted {
        Wanted::Index(k) => tracker.frames() > k,
        Wanted::Latest => true,
    };
    let in_memory = newest.filter(|n| {
        let index = n.record.index as usize;
        !reached && wanted == Wanted::Index(index) && tracker.frames() == index
    });
    if let Some(newest) = in_memory {
        tracker.observe(&newest.frame);
        return Ok(Some(Some(tracker.panels(&newest.frame))));
    }
    Ok(Some(
        last.filter(|_| reached).map(|frame| tracker.panels(&frame)),
    ))
}

fn no_frame(id: &str, wanted: Wanted) -> ApiError {
    ApiError::NotFound(match wanted {
        Wanted::Index(k) => format!("job {id} has no frame {k} (yet)"),
        Wanted::Latest => format!("job {id} has not recorded a frame yet"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_is_an_index_or_latest() {
        assert_eq!(Wanted::parse(None).unwrap(), Wanted::Latest);
        assert_eq!(Wanted::parse(Some("latest")).unwrap(), Wanted::Latest);
        assert_eq!(Wanted::parse(Some("7")).unwrap(), Wanted::Index(7));
        for bad in ["-1", "last", "1.5", ""] {
            let e = Wanted::parse(Some(bad)).unwrap_err().to_string();
            assert!(e.starts_with("frame must be"), "{bad}: {e}");
        }
    }
}
