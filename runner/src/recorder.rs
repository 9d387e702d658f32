//! The MCAP recorder of a job (docs/design.md §2, layout in [`sph_proto::mcap_layout`]).
//!
//! A recording is written to `{path}.partial` and renamed to `path` by [`Recorder::finish`], so
//! a file under the final name is always complete. What it holds, in file order:
//!
//! - the four schemas and channels (`/diagnostics`, `/particles`, `/boundary`, `/status`), then
//!   the case JSON as the attachment `case.json` and as the metadata record `case` `{json}`;
//! - the messages, in the order they were given, `log_time = publish_time =
//!   mcap_layout::log_time(t)`, clamped so that `log_time` never decreases in file order.
//!
//! Sequence numbers: on `/diagnostics`, `/particles` and `/boundary` the sequence is the step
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

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{PackedElementField, PointCloud, Pose, Quaternion, Timestamp, Vector3};
use foxglove::Encode;
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::{DiagnosticsRecord, StatusRecord};

/// Target uncompressed size of a chunk. 1 MiB holds a few thousand diagnostics messages or a
/// frame of ~12 000 particles; a frame larger than this gets a chunk of its own.
pub const CHUNK_SIZE: u64 = 1024 * 1024;

/// The longest wall time written data stays in memory before it reaches the file.
pub const FLUSH_INTERVAL: Duration = Duration::from_secs(2);

/// Why recording (or reading a recording) failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Mcap(String),
    /// The file is an MCAP but not a recording as this crate writes it (a bad message, a
    /// frame whose arrays differ in length, a name without `.partial`…).
    #[error("{0}")]
    Format(String),
}

impl From<mcap::McapError> for RecordError {
    /// An io error stays one, so that its kind (a full disk) can still be told.
    fn from(e: mcap::McapError) -> Self {
        match e {
            mcap::McapError::Io(e) => RecordError::Io(e),
            e => RecordError::Mcap(e.to_string()),
        }
    }
}

/// The error of a job stopped by a full disk (or an exhausted quota).
pub const NO_SPACE: &str = "no space left on device while writing the recording";

/// `ENOSPC` and `EDQUOT`: Linux's numbers (std names the first `StorageFull`).
const ENOSPC: i32 = 28;
#[cfg(target_os = "linux")]
const EDQUOT: i32 = 122;
#[cfg(not(target_os = "linux"))]
const EDQUOT: i32 = 69;

/// Whether `e`, or any error it wraps, is a full disk or an exhausted quota. The io error may
/// sit under other errors (the recorder's, mcap's, anyhow's context) or inside another
/// `io::Error` (zstd wraps the writer's), so the whole chain is searched.
pub fn is_storage_full(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut next = Some(e);
    while let Some(e) = next {
        if let Some(io) = e.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::StorageFull
                || matches!(io.raw_os_error(), Some(ENOSPC | EDQUOT))
            {
                return true;
            }
            if io.get_ref().is_some_and(|inner| is_storage_full(inner)) {
                return true;
            }
        }
        next = e.source();
    }
    false
}

/// `{path}.partial`, where a recording is written until it is finished.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut s: OsString = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// The final name of a `….partial` file, `None` when the name does not end in `.partial`.
pub fn final_path(partial: &Path) -> Option<PathBuf> {
    let s = partial.to_str()?;
    let stem = s.strip_suffix(".partial")?;
    (!stem.is_empty()).then(|| PathBuf::from(stem))
}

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

/// Adds the `/status` schema and channel (json, `sph.Status`), returning the channel id.
pub(crate) fn add_status_channel(w: &mut McapWriter) -> Result<u16, RecordError> {
    let schema = w.add_schema(layout::STATUS_SCHEMA, "jsonschema", &status_schema())?;
    Ok(w.add_channel(schema, layout::STATUS_TOPIC, "json", &BTreeMap::new())?)
}

/// A [`Timestamp`] of simulation time `t`, to the nanosecond (as [`log_time`] rounds it).
fn timestamp(t: f64) -> Timestamp {
    let ns = log_time(t) - layout::LOG_TIME_OFFSET_NS;
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

/// The `foxglove.PointCloud` of a frame: one point per particle, the packed little-endian
/// FLOAT64 fields of [`layout::POINT_FIELDS`], stride 88, identity pose, timestamp = `f.t`.
pub fn point_cloud(f: &Frame) -> Result<PointCloud, RecordError> {
    let n = f.x.len();
    let lengths = [
        f.v.len(),
        f.rho.len(),
        f.p.len(),
        f.u.len(),
        f.h.len(),
        f.m.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        return Err(RecordError::Format(format!(
            "frame of step {}: {n} positions but arrays of lengths {lengths:?}",
            f.step
        )));
    }
    let mut data = Vec::with_capacity(n * layout::POINT_STRIDE as usize);
    for i in 0..n {
        let [x, y, z] = f.x[i];
        let [vx, vy, vz] = f.v[i];
        for value in [
            x, y, z, vx, vy, vz, f.rho[i], f.p[i], f.u[i], f.h[i], f.m[i],
        ] {
            data.extend_from_slice(&value.to_le_bytes());
        }
    }
    Ok(PointCloud {
        timestamp: Some(timestamp(f.t)),
        frame_id: layout::FRAME_ID.to_string(),
        pose: Some(Pose {
            position: Some(Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            }),
            orientation: Some(Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        }),
        point_stride: layout::POINT_STRIDE,
        fields: layout::POINT_FIELDS
            .iter()
            .enumerate()
            .map(|(k, name)| PackedElementField {
                name: (*name).to_string(),
                offset: 8 * k as u32,
                r#type: NumericType::Float64 as i32,
            })
            .collect(),
        data: data.into(),
    })
}

/// The step as an MCAP sequence number (saturating; 4·10⁹ steps are out of reach).
fn step_sequence(step: u64) -> u32 {
    u32::try_from(step).unwrap_or(u32::MAX)
}

/// What the job thread and the flusher share.
struct State {
    /// `None` once taken by `finish` or after a failed flush.
    writer: Option<McapWriter>,
    /// Messages were written since the last flush.
    dirty: bool,
    last_flush: Instant,
    stop: bool,
    /// A failure of the flusher, reported by the next call of the recorder.
    error: Option<RecordError>,
}

struct Shared {
    state: Mutex<State>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Finishes the open chunk whenever data has waited [`FLUSH_INTERVAL`], then syncs the file
/// without holding the lock.
fn flusher(shared: Arc<Shared>, file: File) {
    let mut st = shared.lock();
    loop {
        if st.stop {
            return;
        }
        let now = Instant::now();
        let due = st.last_flush + FLUSH_INTERVAL;
        if st.dirty && now >= due {
            st.dirty = false;
            st.last_flush = now;
            let flushed = st.writer.as_mut().map(|w| w.flush());
            if let Some(Err(e)) = flushed {
                st.error = Some(e.into());
                st.writer = None;
                return;
            }
            drop(st);
            let synced = file.sync_data();
            st = shared.lock();
            if let Err(e) = synced {
                st.error = Some(e.into());
                return;
            }
            continue;
        }
        let wait = if st.dirty { due - now } else { FLUSH_INTERVAL };
        st = shared
            .wake
            .wait_timeout(st, wait)
            .unwrap_or_else(PoisonError::into_inner)
            .0;
    }
}

#[derive(Debug, Clone, Copy)]
struct Channels {
    diagnostics: u16,
    particles: u16,
    boundary: u16,
    status: u16,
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
        w.flush()?;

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
            status_sequence: 0,
            last_log_time: log_time(0.0),
            buf: Vec::new(),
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
        let cloud = point_cloud(f)?;
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        Encode::encode(&cloud, &mut buf).map_err(|e| RecordError::Format(e.to_string()))?;
        let written = self.write(channel, step_sequence(f.step), f.t, &buf);
        self.buf = buf;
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

/// Makes a rename durable (best effort: not every platform can open a directory).
pub(crate) fn sync_dir(path: &Path) {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_is_found_under_the_wrappers() {
        let full = std::io::Error::from_raw_os_error(ENOSPC);
        assert!(is_storage_full(&full));
        let quota = std::io::Error::from_raw_os_error(EDQUOT);
        assert!(is_storage_full(&quota));
        // mcap's io error, then ours (the conversion keeps it an io error).
        let ours = RecordError::from(mcap::McapError::Io(std::io::Error::from_raw_os_error(
            ENOSPC,
        )));
        assert!(is_storage_full(&ours));
        assert_ne!(
            ours.to_string(),
            "I/O error from writing, or reading a compression stream"
        );
        // An io error inside an io error (zstd's writer), boxed as an observer's error.
        let wrapped = std::io::Error::other(std::io::Error::from(std::io::ErrorKind::StorageFull));
        let boxed: crate::ObserverError = Box::new(RecordError::Io(wrapped));
        assert!(is_storage_full(&*boxed));
        let other = RecordError::Io(std::io::Error::from(std::io::ErrorKind::PermissionDenied));
        assert!(!is_storage_full(&other));
    }

    #[test]
    fn partial_names() {
        let p = Path::new("/data/jobs/7/run.mcap");
        assert_eq!(
            partial_path(p),
            PathBuf::from("/data/jobs/7/run.mcap.partial")
        );
        assert_eq!(final_path(&partial_path(p)).as_deref(), Some(p));
        assert_eq!(final_path(Path::new("run.mcap")), None);
        assert_eq!(final_path(Path::new(".partial")), None);
    }

    #[test]
    fn timestamps_round_like_log_time() {
        let ts = timestamp(1.25e-3);
        assert_eq!((ts.sec(), ts.nsec()), (0, 1_250_000));
        let ts = timestamp(2.5);
        assert_eq!((ts.sec(), ts.nsec()), (2, 500_000_000));
        assert_eq!(timestamp(-1.0).total_nanos(), 0);
    }

    #[test]
    fn point_cloud_layout() {
        let f = Frame {
            step: 3,
            t: 0.5,
            x: vec![[1.0, 2.0, 3.0], [4.0, 0.0, 0.0]],
            v: vec![[0.1, 0.2, 0.3], [0.0; 3]],
            rho: vec![1.0, 2.0],
            p: vec![0.5, 0.6],
            u: vec![2.5, 2.6],
            h: vec![0.01, 0.02],
            m: vec![1e-3, 2e-3],
        };
        let pc = point_cloud(&f).unwrap();
        assert_eq!(pc.point_stride, 88);
        assert_eq!(pc.data.len(), 2 * 88);
        assert_eq!(pc.fields.len(), 11);
        assert_eq!(pc.fields[10].name, "m");
        assert_eq!(pc.fields[10].offset, 80);
        let m1 = f64::from_le_bytes(pc.data[88 + 80..88 + 88].try_into().unwrap());
        assert_eq!(m1, 2e-3);
        let mut bad = f.clone();
        bad.h.pop();
        assert!(matches!(point_cloud(&bad), Err(RecordError::Format(_))));
    }
}
