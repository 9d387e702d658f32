//! The MCAP recorder of a job (docs/design.md §2, layout in [`sph_proto::mcap_layout`]).
//!
//! A recording is written to `{path}.partial` and renamed to `path` by [`Recorder::finish`], so
//! a file under the final name is always complete. What it holds, in file order:
//!
//! - the schemas and channels (`/diagnostics`, `/particles`, `/boundary`, `/status`,
//!   `/probes`), then
//!   the case JSON as the attachment `case.json` and as the metadata record `case` `{json}`,
//!   and each geometry file the case carries as the attachment `geometry/NAME` (`model/stl`);
//! - the messages, in the order they were given, `log_time = publish_time =
//!   mcap_layout::log_time(t)`, clamped so that `log_time` never decreases in file order.
//!
//! Sequence numbers: on `/diagnostics`, `/particles`, `/boundary` and `/probes` the sequence is the step
//! the message belongs to (so a point cloud carries its step, which `foxglove.PointCloud` has no
//! field for; [`crate::recording`] reads it back), on `/status` a per-channel counter from 0.
//!
//! Chunks are zstd-compressed ([`CHUNK_SIZE`] uncompressed per chunk), on the calling thread:
//! `compression_threads(0)`, which mcap passes to zstd as `NbWorkers(0)`, single-threaded
//! compression with no worker thread (mcap's default is one worker per physical CPU, for every
//! file). A background thread finishes the open chunk and hands it to the OS at least every
//! [`FLUSH_INTERVAL`] of wall time while there is unwritten data, then `fdatasync`s outside the
//! lock, so a crash (of the process or of the machine) loses at most that much, even while one
//! engine step takes longer than that. What a crash leaves behind is read back by
//! [`crate::recording::recover_partial`].

mod error;
mod flusher;
mod paths;
mod point_cloud;
mod resume;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use foxglove::messages::PointCloud;
use foxglove::Encode;
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::{DiagnosticsRecord, ProbesRecord, StatusRecord};

pub use error::{is_storage_full, RecordError, NO_SPACE};
use flusher::{flusher, Shared, State};
pub(crate) use paths::sync_dir;
pub use paths::{final_path, partial_path};
pub use point_cloud::{encode_point_cloud, point_cloud};
pub use resume::resume_source_path;

/// Target uncompressed size of a chunk. 1 MiB holds a few thousand diagnostics messages or a
/// frame of ~12 000 particles; a frame larger than this gets a chunk of its own.
pub const CHUNK_SIZE: u64 = 1024 * 1024;

/// The largest encoding buffer kept from one point cloud to the next.
const KEPT_BUFFER: usize = 4 * CHUNK_SIZE as usize;

/// The longest wall time written data stays in memory before it reaches the file.
pub const FLUSH_INTERVAL: Duration = Duration::from_secs(2);

/// The writer options of every recording (also used by recovery).
pub(crate) fn write_options() -> WriteOptions {
    WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .chunk_size(Some(CHUNK_SIZE))
        .compression_threads(0)
        .library(format!(
            "sph-runner/{} {}",
            env!("CARGO_PKG_VERSION"),
            mcap::LIBRARY_IDENTIFIER
        ))
}

pub(crate) type McapWriter = mcap::Writer<BufWriter<File>>;

/// The JSON schema of the `/diagnostics` messages.
pub(crate) fn diagnostics_schema() -> Vec<u8> {
    serde_json::to_vec(&schemars::schema_for!(DiagnosticsRecord)).expect("a schema serialises")
}

/// The JSON schema of the `/status` messages.
pub(crate) fn status_schema() -> Vec<u8> {
    serde_json::to_vec(&schemars::schema_for!(StatusRecord)).expect("a schema serialises")
}

/// The JSON schema of the `/probes` messages.
pub(crate) fn probes_schema() -> Vec<u8> {
    serde_json::to_vec(&schemars::schema_for!(ProbesRecord)).expect("a schema serialises")
}

/// Adds the `/probes` schema and channel (json, `sph.Probes`), returning the channel id.
pub(crate) fn add_probes_channel(w: &mut McapWriter) -> Result<u16, RecordError> {
    let schema = w.add_schema(layout::PROBES_SCHEMA, "jsonschema", &probes_schema())?;
    Ok(w.add_channel(schema, layout::PROBES_TOPIC, "json", &BTreeMap::new())?)
}

/// Adds the `/status` schema and channel (json, `sph.Status`), returning the channel id.
pub(crate) fn add_status_channel(w: &mut McapWriter) -> Result<u16, RecordError> {
    let schema = w.add_schema(layout::STATUS_SCHEMA, "jsonschema", &status_schema())?;
    Ok(w.add_channel(schema, layout::STATUS_TOPIC, "json", &BTreeMap::new())?)
}

/// The step as an MCAP sequence number (saturating; 4·10⁹ steps are out of reach).
fn step_sequence(step: u64) -> u32 {
    u32::try_from(step).unwrap_or(u32::MAX)
}

#[derive(Debug, Clone, Copy)]
struct Channels {
    diagnostics: u16,
    particles: u16,
    boundary: u16,
    status: u16,
    probes: u16,
}

/// Writes one job's MCAP file.
pub struct Recorder {
    path: PathBuf,
    partial: PathBuf,
    shared: Arc<Shared>,
    flusher: Option<JoinHandle<()>>,
    channels: Channels,
    status_sequence: u32,
    last_log_time: u64,
    /// Reused encoding buffer of the point clouds.
    buf: Vec<u8>,
    /// The file, for [`Recorder::sync`].
    file: File,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("path", &self.path)
            .field("partial", &self.partial)
            .field("last_log_time", &self.last_log_time)
            .finish_non_exhaustive()
    }
}

impl Recorder {
    /// Starts `{path}.partial` (creating the parent directory if missing) with the schemas,
    /// the channels and the case stored in it, and flushes that much to the file.
    pub fn create(path: &Path, case_json: &str) -> Result<Self, RecordError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        let partial = partial_path(path);
        let file = File::create(&partial)?;
        let sync_handle = file.try_clone()?;
        let mut w = write_options().create(BufWriter::new(file))?;

        let diagnostics_schema = w.add_schema(
            layout::DIAGNOSTICS_SCHEMA,
            "jsonschema",
            &diagnostics_schema(),
        )?;
        let cloud = <PointCloud as Encode>::get_schema().expect("PointCloud has a schema");
        debug_assert_eq!(cloud.name, layout::POINT_CLOUD_SCHEMA);
        let cloud_schema = w.add_schema(&cloud.name, &cloud.encoding, &cloud.data)?;
        let none = BTreeMap::new();
        let channels = Channels {
            diagnostics: w.add_channel(
                diagnostics_schema,
                layout::DIAGNOSTICS_TOPIC,
                "json",
                &none,
            )?,
            particles: w.add_channel(
                cloud_schema,
                layout::PARTICLES_TOPIC,
                &<PointCloud as Encode>::get_message_encoding(),
                &none,
            )?,
            boundary: w.add_channel(
                cloud_schema,
                layout::BOUNDARY_TOPIC,
                &<PointCloud as Encode>::get_message_encoding(),
                &none,
            )?,
            status: add_status_channel(&mut w)?,
            probes: add_probes_channel(&mut w)?,
        };
        w.attach(&mcap::Attachment {
            log_time: log_time(0.0),
            create_time: log_time(0.0),
            name: layout::CASE_ATTACHMENT.to_string(),
            media_type: "application/json".to_string(),
            data: case_json.as_bytes().into(),
        })?;
        w.write_metadata(&mcap::records::Metadata {
            name: layout::CASE_METADATA.to_string(),
            metadata: BTreeMap::from([("json".to_string(), case_json.to_string())]),
        })?;
        // Each geometry file on its own too, so that tools read the meshes without the case.
        for (name, bytes) in crate::geometry::carried_files(case_json) {
            w.attach(&mcap::Attachment {
                log_time: log_time(0.0),
                create_time: log_time(0.0),
                name: format!("{}{name}", layout::GEOMETRY_ATTACHMENT_PREFIX),
                media_type: "model/stl".to_string(),
                data: bytes.into(),
            })?;
        }
        w.flush()?;

        Self::start(path, partial, w, sync_handle, channels, 0, log_time(0.0))
    }

    /// A recorder writing on with `w` (its schemas and channels in place): the flusher started.
    fn start(
        path: &Path,
        partial: PathBuf,
        w: McapWriter,
        sync_handle: File,
        channels: Channels,
        status_sequence: u32,
        last_log_time: u64,
    ) -> Result<Self, RecordError> {
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                writer: Some(w),
                dirty: false,
                last_flush: Instant::now(),
                stop: false,
                error: None,
            }),
            wake: Condvar::new(),
        });
        let file = sync_handle.try_clone()?;
        let flusher = {
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name("sph-recording-flush".into())
                .spawn(move || flusher(shared, sync_handle))?
        };
        Ok(Recorder {
            path: path.to_path_buf(),
            partial,
            shared,
            flusher: Some(flusher),
            channels,
            status_sequence,
            last_log_time,
            buf: Vec::new(),
            file,
        })
    }

    /// The final name of the recording.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where the recording is written until [`Self::finish`].
    pub fn partial_path(&self) -> &Path {
        &self.partial
    }

    /// Writes one message at simulation time `t`.
    fn write(
        &mut self,
        channel_id: u16,
        sequence: u32,
        t: f64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        let time = log_time(t).max(self.last_log_time);
        let mut st = self.shared.lock();
        if let Some(e) = st.error.take() {
            return Err(e);
        }
        let w = st
            .writer
            .as_mut()
            .ok_or_else(|| RecordError::Mcap("the recording is closed".into()))?;
        w.write_to_known_channel(
            &MessageHeader {
                channel_id,
                sequence,
                log_time: time,
                publish_time: time,
            },
            data,
        )?;
        st.dirty = true;
        drop(st);
        self.last_log_time = time;
        Ok(())
    }

    /// One step's diagnostics on `/diagnostics` (sequence = step).
    pub fn diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), RecordError> {
        let json = serde_json::to_vec(d).map_err(|e| RecordError::Format(e.to_string()))?;
        self.write(self.channels.diagnostics, step_sequence(d.step), d.t, &json)
    }

    fn cloud(&mut self, channel: u16, f: &Frame) -> Result<(), RecordError> {
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        encode_point_cloud(f, &mut buf)?;
        let written = self.write(channel, step_sequence(f.step), f.t, &buf);
        // Kept for the next frame only while small: the walls' frame, given once, would
        // otherwise hold its size for the whole run.
        if buf.capacity() <= KEPT_BUFFER {
            self.buf = buf;
        }
        written
    }

    /// A full frame of the fluid particles on `/particles` (sequence = step).
    pub fn particles(&mut self, f: &Frame) -> Result<(), RecordError> {
        self.cloud(self.channels.particles, f)
    }

    /// The wall/boundary particles on `/boundary` (sequence = step): at t = 0 and whenever
    /// they move.
    pub fn boundary(&mut self, f: &Frame) -> Result<(), RecordError> {
        self.cloud(self.channels.boundary, f)
    }

    /// The probes sampled at one step on `/probes` (sequence = step).
    pub fn probes(&mut self, r: &ProbesRecord) -> Result<(), RecordError> {
        let json = serde_json::to_vec(r).map_err(|e| RecordError::Format(e.to_string()))?;
        self.write(self.channels.probes, step_sequence(r.step), r.t, &json)
    }

    /// A status change on `/status`.
    pub fn status(&mut self, s: &StatusRecord) -> Result<(), RecordError> {
        let json = serde_json::to_vec(s).map_err(|e| RecordError::Format(e.to_string()))?;
        let sequence = self.status_sequence;
        self.write(self.channels.status, sequence, s.t, &json)?;
        self.status_sequence += 1;
        Ok(())
    }

    /// Finishes the open chunk and hands everything written so far to the OS now (the flusher
    /// does this on its own at least every [`FLUSH_INTERVAL`]); the `.partial` file is then
    /// readable up to here, e.g. by [`crate::recording::for_each_message_lenient`].
    pub fn flush(&mut self) -> Result<(), RecordError> {
        let mut st = self.shared.lock();
        if let Some(e) = st.error.take() {
            return Err(e);
        }
        let w = st
            .writer
            .as_mut()
            .ok_or_else(|| RecordError::Mcap("the recording is closed".into()))?;
        w.flush()?;
        st.dirty = false;
        st.last_flush = Instant::now();
        Ok(())
    }

    /// [`Self::flush`], then the file's data on the disk (before a checkpoint: a run resumed
    /// from it finds every earlier step in the recording, even after a power loss).
    pub fn sync(&mut self) -> Result<(), RecordError> {
        self.flush()?;
        self.file.sync_data()?;
        Ok(())
    }

    /// Stops the flusher and takes the writer back.
    fn stop_flusher(&mut self) -> Result<Option<McapWriter>, RecordError> {
        self.shared.lock().stop = true;
        self.shared.wake.notify_all();
        if let Some(handle) = self.flusher.take() {
            let _ = handle.join();
        }
        let mut st = self.shared.lock();
        if let Some(e) = st.error.take() {
            return Err(e);
        }
        Ok(st.writer.take())
    }

    /// Writes the summary and footer, syncs the file and renames `.partial` to its final
    /// name, which it returns.
    pub fn finish(mut self) -> Result<PathBuf, RecordError> {
        let mut w = self
            .stop_flusher()?
            .ok_or_else(|| RecordError::Mcap("the recording is closed".into()))?;
        w.finish()?;
        let file = w
            .into_inner()
            .into_inner()
            .map_err(|e| RecordError::Io(e.into_error()))?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.partial, &self.path)?;
        sync_dir(&self.path);
        Ok(std::mem::take(&mut self.path))
    }
}

impl Drop for Recorder {
    /// A recorder dropped without [`Recorder::finish`] (a panic) stops its flusher; the mcap
    /// writer then closes the file, which stays `.partial` for recovery.
    fn drop(&mut self) {
        if self.flusher.is_some() {
            let _ = self.stop_flusher();
        }
    }
}
