//! `GET /v1/jobs/{id}/export?format=vtp|vtu`: a finished job's recording as ParaView files
//! (the same files as `sph export`, [`sph_runner::export`]) in one zip archive.
//!
//! The archive is built in an anonymous temporary file in the job's directory (gone when
//! closed, even after a crash), never in memory, and then streamed. Entries are stored
//! uncompressed: VTK's binary floats barely compress, and the entries stay byte for byte the
//! files `sph export` writes. One heavy-read slot is held from the build to the last byte.

use std::fs::File;
use std::io::{self, BufWriter, Seek, Write};

use axum::body::{Body, Bytes};
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use sph_runner::export::{self, ExportError, Format, Sink};
use tokio::io::AsyncReadExt;
use tokio::sync::OwnedSemaphorePermit;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use super::{blocking, heavy_read, job_id};
use crate::error::ApiError;
use crate::state::AppState;

pub const ZIP: &str = "application/zip";

/// Bytes handed to the connection at once.
const CHUNK: usize = 64 * 1024;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportParams {
    format: Option<String>,
}

/// Writes each exported file as a stored zip entry.
struct ZipSink(ZipWriter<BufWriter<File>>);

impl Sink for ZipSink {
    fn file(
        &mut self,
        name: &str,
        body: &mut dyn FnMut(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()> {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Stored)
            // A frame of millions of particles may pass 4 GiB.
            .large_file(true);
        self.0.start_file(name, options).map_err(io::Error::other)?;
        body(&mut self.0)
    }
}

/// `GET /v1/jobs/{id}/export`: 400 for a `format` other than `vtp` (the default) or `vtu`,
/// 409 while the job is not finished or when its recording is unreadable, 404 when it has
/// none.
pub async fn export(
    State(state): State<AppState>,
    Path(id): Path<String>,
    params: Result<Query<ExportParams>, QueryRejection>,
) -> Result<Response, ApiError> {
    let params = params
        .map(|Query(p)| p)
        .map_err(|e| ApiError::BadRequest(e.body_text()))?;
    let name = params.format.as_deref().unwrap_or("vtp");
    let format: Format = name
        .parse()
        .map_err(|e| ApiError::BadRequest(format!("format: {e}")))?;
    let job = state.job(&job_id(id)?).await?;
    let status = job.status();
    if !status.is_terminal() {
        return Err(ApiError::Conflict(format!(
            "job {} is {}: it can be exported once it has finished",
            job.id,
            status.as_str()
        )));
    }
    let recording = state.jobs.store().recording(&job.id);
    if !tokio::fs::try_exists(&recording).await.unwrap_or(false) {
        return Err(ApiError::NotFound(format!(
            "job {} has no finished recording to export",
            job.id
        )));
    }
    let permit = heavy_read(&state)?;
    let dir = state.jobs.store().dir(&job.id);
    let id = job.id.clone();
    let (file, length) = blocking(move || {
        let file = tempfile::tempfile_in(&dir).map_err(ApiError::internal)?;
        let mut sink = ZipSink(ZipWriter::new(BufWriter::new(file)));
        export::export(&recording, format, &mut sink).map_err(|e| match e {
            ExportError::Recording(e) => {
                ApiError::Conflict(format!("the recording of job {id} is unreadable: {e}"))
            }
            ExportError::Write(e) => ApiError::internal(e),
        })?;
        let mut file = sink
            .0
            .finish()
            .map_err(ApiError::internal)?
            .into_inner()
            .map_err(|e| ApiError::internal(e.into_error()))?;
        let length = file.stream_position().map_err(ApiError::internal)?;
        file.rewind().map_err(ApiError::internal)?;
        Ok((file, length))
    })
    .await?;
    let body =
        futures_util::stream::unfold(Some((tokio::fs::File::from_std(file), permit)), next_chunk);
    let disposition = format!(
        "attachment; filename=\"{}-{}.zip\"",
        job.id,
        format.extension()
    );
    Ok((
        [
            (header::CONTENT_TYPE, ZIP.to_string()),
            (header::CONTENT_LENGTH, length.to_string()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        Body::from_stream(body),
    )
        .into_response())
}

/// The archive's next chunk; the slot is released with the file after the last one.
async fn next_chunk(
    state: Option<(tokio::fs::File, OwnedSemaphorePermit)>,
) -> Option<(
    io::Result<Bytes>,
    Option<(tokio::fs::File, OwnedSemaphorePermit)>,
)> {
    let (mut file, permit) = state?;
    let mut buf = vec![0; CHUNK];
    match file.read(&mut buf).await {
        Ok(0) => None,
        Ok(n) => {
            buf.truncate(n);
            Some((Ok(Bytes::from(buf)), Some((file, permit))))
        }
        Err(e) => Some((Err(e), None)),
    }
}
