//! Reading a job's MCAP recording back (the layout [`crate::recorder`] writes), and recovering
//! the `.partial` file a crash left behind.
//!
//! - [`read`] loads a whole finished recording into a [`Recording`].
//! - [`for_each_message`] streams one in file order, for replay and for files too large to
//!   hold: every decoded [`Message`] is handed to a callback with its `log_time`, and the
//!   callback returns [`ControlFlow::Break`] to stop early (a viewer went away).
//!   [`for_each_message_lenient`] does the same on a file that may be truncated (no footer, a
//!   torn last chunk) and stops quietly at the first record it cannot read.
//! - [`recover_partial`] (and [`recover`], which says more) turns a crash's `.partial` into a
//!   finished recording under the final name.
//!
//! All three read linearly (mcap's sans-io `LinearReader`, chunks decompressed in memory and
//! their CRC checked before any of their messages is used), so none needs the summary section.
//!
//! A frame's step is the MCAP sequence number of its message (the recorder writes the step
//! there); its time is the point cloud's timestamp, which has nanosecond resolution, replaced
//! by the exact `t` of the step's diagnostics when those precede it (as the runner writes them).

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Read, Seek, SeekFrom};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::PointCloud;
use foxglove::Decode;
use mcap::records::{MessageHeader, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::{DiagnosticsRecord, JobStatus, StatusRecord};

use crate::recorder::{add_status_channel, final_path, sync_dir, write_options, RecordError};

/// A whole recording, decoded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    /// The case as submitted (the `case.json` attachment, else the `case` metadata record).
    pub case_json: Option<String>,
    /// `/diagnostics`, in file order.
    pub diagnostics: Vec<DiagnosticsRecord>,
    /// `/status`, in file order; the last one is the terminal status of a finished job.
    pub statuses: Vec<StatusRecord>,
    /// `/particles`, in file order.
    pub frames: Vec<Frame>,
    /// `/boundary`, in file order.
    pub boundary: Vec<Frame>,
}

/// One decoded message of a recording.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// The case JSON, once, before the first message (from the attachment or metadata record).
    Case(String),
    Diagnostics(DiagnosticsRecord),
    Status(StatusRecord),
    Particles(Frame),
    Boundary(Frame),
}

/// How a streaming read ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Tail {
    /// The whole file was read, up to its footer.
    Complete,
    /// The callback returned [`ControlFlow::Break`].
    Stopped,
    /// (Lenient reads only.) The file ends, or stops being valid, before its footer: everything
    /// before the first unreadable record was delivered.
    Truncated { reason: String },
}

/// Largest read handed to the reader at once (it asks again for the rest).
const READ_SIZE_LIMIT: usize = 4 << 20;

/// Reads `path`'s records linearly, handing each to `f`. A lenient read ends at the first record
/// that cannot be read instead of failing; errors of `f` always propagate.
fn scan_records(
    path: &Path,
    lenient: bool,
    f: impl FnMut(Record<'_>) -> Result<ControlFlow<()>, RecordError>,
) -> Result<Tail, RecordError> {
    scan_file(File::open(path)?, lenient, None, f)
}

/// A file still being written, read only up to the end of its last complete top-level record.
/// The mcap writer streams a chunk behind a placeholder header (length `!0`) and writes the
/// real header once the chunk is complete (its data is in the file by then: the `BufWriter`
/// writes its buffer out before seeking back), so a reader that ran into the open chunk would
/// take it for a corrupt one.
struct Growing {
    file: File,
    /// Where the next read starts.
    pos: u64,
    /// The end of the last complete record (of the magic, at first).
    end: u64,
}

/// The opcode and length of a record.
const RECORD_HEAD: usize = 9;

impl Growing {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.pos == self.end {
            self.advance()?;
        }
        let n = usize::try_from(self.end - self.pos).map_or(buf.len(), |n| n.min(buf.len()));
        if n == 0 {
            return Ok(0);
        }
        self.file.seek(SeekFrom::Start(self.pos))?;
        let n = self.file.read(&mut buf[..n])?;
        self.pos += n as u64;
        Ok(n)
    }

    /// Moves `end` past the next record if it is all in the file.
    fn advance(&mut self) -> std::io::Result<()> {
        let len = self.file.metadata()?.len();
        if self.end == 0 {
            if len >= mcap::MAGIC.len() as u64 {
                self.end = mcap::MAGIC.len() as u64;
            }
            return Ok(());
        }
        let mut head = [0u8; RECORD_HEAD];
        self.file.seek(SeekFrom::Start(self.end))?;
        let mut got = 0;
        while got < RECORD_HEAD {
            match self.file.read(&mut head[got..])? {
                0 => return Ok(()),
                n => got += n,
            }
        }
        let record_len = u64::from_le_bytes(head[1..].try_into().expect("8 bytes"));
        let end = (record_len != u64::MAX)
            .then(|| self.end.checked_add(RECORD_HEAD as u64 + record_len))
            .flatten();
        if let Some(end) = end.filter(|&end| end <= len) {
            self.end = end;
        }
        Ok(())
    }
}

/// [`scan_records`] over an open file. With `follow`, the file may still be growing: it is read
/// up to its last complete record, and there `follow()` is asked whether to wait for more (it
/// does the waiting and returns `true`) or to stop (`false`). Without it, a record claiming
/// more bytes than the file has left ends the read as truncated before anything is allocated
/// for it.
pub(crate) fn scan_file(
    file: File,
    lenient: bool,
    mut follow: Option<&mut dyn FnMut() -> bool>,
    mut f: impl FnMut(Record<'_>) -> Result<ControlFlow<()>, RecordError>,
) -> Result<Tail, RecordError> {
    let mut left = file.metadata()?.len();
    // A file being written grows past what it holds now: its records are only read once they
    // are complete in the file (`Growing`), so only a finished file's size bounds them.
    let limit = record_length_limit(if follow.is_some() { u64::MAX } else { left });
    let (mut plain, mut growing) = match follow {
        Some(_) => (
            None,
            Some(Growing {
                file,
                pos: 0,
                end: 0,
            }),
        ),
        None => (Some(file), None),
    };
    let options = LinearReaderOptions::default()
        .with_record_length_limit(limit)
        .with_prevalidate_chunk_crcs(true)
        .with_skip_end_magic(lenient);
    let mut reader = LinearReader::new_with_options(options);
    let bad = |e: mcap::McapError| -> Result<Tail, RecordError> {
        if lenient {
            Ok(Tail::Truncated {
                reason: e.to_string(),
            })
        } else {
            Err(e.into())
        }
    };
    while let Some(event) = reader.next_event() {
        match event {
            Err(e) => return bad(e),
            Ok(LinearReadEvent::ReadRequest(need)) => {
                // A record is never longer than the rest of the file: a corrupt length field
                // must end the read, not become an allocation (fuzzing found one of 16 PB).
                if follow.is_none() && need as u64 > left {
                    return bad(mcap::McapError::UnexpectedEof);
                }
                let n = loop {
                    let buf = reader.insert(need.min(READ_SIZE_LIMIT));
                    let read = match (growing.as_mut(), plain.as_mut()) {
                        (Some(growing), _) => growing.read(buf),
                        (None, Some(file)) => file.read(buf),
                        (None, None) => Ok(0),
                    };
                    match read {
                        Ok(0) if follow.as_mut().is_some_and(|wait| wait()) => continue,
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => return Err(e.into()),
                    }
                };
                left = left.saturating_sub(n as u64);
                reader.notify_read(n);
            }
            Ok(LinearReadEvent::Record { opcode, data }) => {
                let record = match mcap::parse_record(opcode, data) {
                    Ok(r) => r,
                    Err(e) => return bad(e),
                };
                // With end magic optional, the footer is where a lenient read stops.
                let footer = matches!(record, Record::Footer(_));
                if f(record)?.is_break() {
                    return Ok(Tail::Stopped);
                }
                if footer && lenient {
                    return Ok(Tail::Complete);
                }
            }
        }
    }
    Ok(if lenient {
        Tail::Truncated {
            reason: "the file ends before its footer".into(),
        }
    } else {
        // A strict reader returns `None` only after the end magic, which follows the footer.
        Tail::Complete
    })
}

/// The longest record, compressed or not, that a file of `file_len` bytes may hold: 64 times
/// the file, and at least 64 MiB. zstd shrinks a frame of float64 columns a few times (×3 on
/// the seeds of `fuzz/`, more for fields that are constant), never ×64, so no recording this
/// crate wrote reaches it; a corrupt length inside a chunk (fuzzing found one of 2^55 bytes)
/// is refused instead of allocated.
fn record_length_limit(file_len: u64) -> usize {
    let limit = file_len.saturating_mul(64).max(64 << 20);
    usize::try_from(limit).unwrap_or(usize::MAX)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Diagnostics,
    Status,
    Particles,
    Boundary,
    Other,
}

/// Turns raw records into [`Message`]s.
#[derive(Debug, Default)]
pub(crate) struct Decoder {
    pub(crate) channels: HashMap<u16, Kind>,
    /// Step and exact time of the latest diagnostics.
    last_diagnostics: Option<(u64, f64)>,
    case_seen: bool,
}

fn format_error(what: &str, e: impl std::fmt::Display) -> RecordError {
    RecordError::Format(format!("{what}: {e}"))
}

impl Decoder {
    pub(crate) fn record(
        &mut self,
        record: Record<'_>,
    ) -> Result<Option<(u64, Message)>, RecordError> {
        Ok(match record {
            Record::Channel(c) => {
                let (kind, encoding) = match c.topic.as_str() {
                    layout::DIAGNOSTICS_TOPIC => (Kind::Diagnostics, "json"),
                    layout::STATUS_TOPIC => (Kind::Status, "json"),
                    layout::PARTICLES_TOPIC => (Kind::Particles, "protobuf"),
                    layout::BOUNDARY_TOPIC => (Kind::Boundary, "protobuf"),
                    _ => (Kind::Other, ""),
                };
                if kind != Kind::Other && c.message_encoding != encoding {
                    return Err(RecordError::Format(format!(
                        "channel {} has encoding {:?}, expected {encoding:?}",
                        c.topic, c.message_encoding
                    )));
                }
                self.channels.insert(c.id, kind);
                None
            }
            Record::Attachment { header, data, .. }
                if header.name == layout::CASE_ATTACHMENT && !self.case_seen =>
            {
                self.case_seen = true;
                let json = String::from_utf8(data.into_owned())
                    .map_err(|e| format_error("case attachment", e))?;
                Some((header.log_time, Message::Case(json)))
            }
            Record::Metadata(m) if m.name == layout::CASE_METADATA && !self.case_seen => {
                match m.metadata.get("json") {
                    Some(json) => {
                        self.case_seen = true;
                        Some((log_time(0.0), Message::Case(json.clone())))
                    }
                    None => None,
                }
            }
            Record::Message { header, data } => self.message(&header, &data)?,
            _ => None,
        })
    }

    fn message(
        &mut self,
        header: &MessageHeader,
        data: &[u8],
    ) -> Result<Option<(u64, Message)>, RecordError> {
        let kind = self.channels.get(&header.channel_id).copied();
        let message = match kind {
            Some(Kind::Diagnostics) => {
                let d: DiagnosticsRecord =
                    serde_json::from_slice(data).map_err(|e| format_error("/diagnostics", e))?;
                self.last_diagnostics = Some((d.step, d.t));
                Message::Diagnostics(d)
            }
            Some(Kind::Status) => Message::Status(
                serde_json::from_slice(data).map_err(|e| format_error("/status", e))?,
            ),
            Some(k @ (Kind::Particles | Kind::Boundary)) => {
                let cloud = PointCloud::decode(data).map_err(|e| format_error("point cloud", e))?;
                let mut frame = frame_from_cloud(&cloud, u64::from(header.sequence))?;
                if let Some((step, t)) = self.last_diagnostics {
                    if step == frame.step && (t - frame.t).abs() <= 1e-9 {
                        frame.t = t;
                    }
                }
                if k == Kind::Particles {
                    Message::Particles(frame)
                } else {
                    Message::Boundary(frame)
                }
            }
            // A topic this crate does not know, or a channel not (yet) declared: skipped.
            Some(Kind::Other) | None => return Ok(None),
        };
        Ok(Some((header.log_time, message)))
    }
}

/// Decodes a `foxglove.PointCloud` of [`layout::POINT_FIELDS`] into a frame of step `step`.
/// Fields are found by name, so their order and the stride may differ from what this crate
/// writes; every one must be FLOAT64.
pub fn frame_from_cloud(cloud: &PointCloud, step: u64) -> Result<Frame, RecordError> {
    let stride = cloud.point_stride as usize;
    let mut offsets = [0usize; 11];
    for (k, name) in layout::POINT_FIELDS.iter().enumerate() {
        let field = cloud
            .fields
            .iter()
            .find(|f| f.name == *name)
            .ok_or_else(|| RecordError::Format(format!("point cloud without field {name:?}")))?;
        if field.r#type != NumericType::Float64 as i32 {
            return Err(RecordError::Format(format!(
                "point cloud field {name:?} is not FLOAT64"
            )));
        }
        offsets[k] = field.offset as usize;
        if offsets[k] + 8 > stride {
            return Err(RecordError::Format(format!(
                "point cloud field {name:?} at offset {} beyond stride {stride}",
                field.offset
            )));
        }
    }
    let data = &cloud.data[..];
    if !data.len().is_multiple_of(stride) {
        return Err(RecordError::Format(format!(
            "point cloud of {} bytes is not a multiple of its stride {stride}",
            data.len()
        )));
    }
    let n = data.len() / stride;
    let value = |i: usize, k: usize| {
        let at = i * stride + offsets[k];
        f64::from_le_bytes(data[at..at + 8].try_into().expect("8 bytes"))
    };
    let t = cloud
        .timestamp
        .map_or(0.0, |ts| ts.total_nanos() as f64 * 1e-9);
    let mut frame = Frame {
        step,
        t,
        x: Vec::with_capacity(n),
        v: Vec::with_capacity(n),
        rho: Vec::with_capacity(n),
        p: Vec::with_capacity(n),
        u: Vec::with_capacity(n),
        h: Vec::with_capacity(n),
        m: Vec::with_capacity(n),
    };
    for i in 0..n {
        frame.x.push([value(i, 0), value(i, 1), value(i, 2)]);
        frame.v.push([value(i, 3), value(i, 4), value(i, 5)]);
        frame.rho.push(value(i, 6));
        frame.p.push(value(i, 7));
        frame.u.push(value(i, 8));
        frame.h.push(value(i, 9));
        frame.m.push(value(i, 10));
    }
    Ok(frame)
}

fn stream(
    path: &Path,
    lenient: bool,
    mut f: impl FnMut(u64, Message) -> ControlFlow<()>,
) -> Result<Tail, RecordError> {
    let mut decoder = Decoder::default();
    scan_records(path, lenient, |record| {
        Ok(match decoder.record(record)? {
            Some((log_time, message)) => f(log_time, message),
            None => ControlFlow::Continue(()),
        })
    })
}

/// Streams a finished recording in file order: `f(log_time, message)` for every message of the
/// four topics (others are skipped) and once for the case. Returns [`Tail::Complete`], or
/// [`Tail::Stopped`] when `f` broke off; a truncated or corrupt file is an error.
pub fn for_each_message(
    path: &Path,
    f: impl FnMut(u64, Message) -> ControlFlow<()>,
) -> Result<Tail, RecordError> {
    stream(path, false, f)
}

/// [`for_each_message`] for a file that may be cut short (a `.partial`, or a recording still
/// being written): ends with [`Tail::Truncated`] at the first record it cannot read. Messages
/// of a chunk are delivered only once the whole chunk is there and its CRC matches.
pub fn for_each_message_lenient(
    path: &Path,
    f: impl FnMut(u64, Message) -> ControlFlow<()>,
) -> Result<Tail, RecordError> {
    stream(path, true, f)
}

/// Reads a whole finished recording.
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    let mut r = Recording::default();
    for_each_message(path, |_, message| {
        match message {
            Message::Case(json) => r.case_json = Some(json),
            Message::Diagnostics(d) => r.diagnostics.push(d),
            Message::Status(s) => r.statuses.push(s),
            Message::Particles(f) => r.frames.push(f),
            Message::Boundary(f) => r.boundary.push(f),
        }
        ControlFlow::Continue(())
    })?;
    Ok(r)
}

/// What [`recover`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    /// The finished recording (the partial's name without `.partial`).
    pub path: PathBuf,
    /// The last status of the recovered file.
    pub status: StatusRecord,
    /// Whether that status was appended (`failed`); `false` when the partial already ended
    /// with a terminal status (the crash came after the run, before the rename).
    pub appended: bool,
    /// Messages copied from the partial.
    pub messages: u64,
    /// How reading the partial ended.
    pub tail: Tail,
}

/// Recovers a `.partial` recording left by a crash: see [`recover`]; returns the final path.
pub fn recover_partial(partial: &Path, reason: &str) -> Result<PathBuf, RecordError> {
    recover(partial, reason).map(|r| r.path)
}

/// Recovers a `.partial` recording left by a crash (no footer, perhaps a torn last chunk): every
/// record readable from its start (schemas, channels, the case, messages of every complete chunk)
/// is copied unchanged into a new file, followed, unless the partial already ends with a
/// terminal status, by a `/status` `failed` with `error = reason` at the last diagnostics'
/// step and time. The new file is written as `{final}.recovering`, synced and renamed to the
/// final name; then the partial is removed.
/// A failed recovery (a full disk, say) leaves no `.recovering` file behind.
pub fn recover(partial: &Path, reason: &str) -> Result<Recovered, RecordError> {
    let path = final_path(partial).ok_or_else(|| {
        RecordError::Format(format!("{} is not a .partial file", partial.display()))
    })?;
    let mut tmp = path.clone().into_os_string();
    tmp.push(".recovering");
    let tmp = PathBuf::from(tmp);
    let recovered = recover_into(partial, reason, path, &tmp);
    if recovered.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    recovered
}

fn recover_into(
    partial: &Path,
    reason: &str,
    path: PathBuf,
    tmp: &Path,
) -> Result<Recovered, RecordError> {
    let mut out = write_options().create(BufWriter::new(File::create(tmp)?))?;

    let mut decoder = Decoder::default();
    let mut status_channel = None;
    let mut status_sequence = 0u32;
    let mut last_log_time = log_time(0.0);
    let mut last_step_t = (0u64, 0.0f64);
    let mut last_status: Option<StatusRecord> = None;
    let mut messages = 0u64;
    let tail = scan_records(partial, true, |record| {
        match &record {
            Record::Schema { header, data } if header.id != 0 => {
                out.add_schema_with_id(header.id, &header.name, &header.encoding, data)?;
            }
            Record::Channel(c) => {
                out.add_channel_with_id(
                    c.id,
                    c.schema_id,
                    &c.topic,
                    &c.message_encoding,
                    &c.metadata,
                )?;
                if c.topic == layout::STATUS_TOPIC {
                    status_channel = Some(c.id);
                }
            }
            Record::Message { header, data } => {
                out.write_to_known_channel(header, data)?;
                messages += 1;
                last_log_time = last_log_time.max(header.log_time);
                if Some(header.channel_id) == status_channel {
                    status_sequence = header.sequence.saturating_add(1);
                }
            }
            Record::Attachment { header, data, .. } => {
                out.attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name.clone(),
                    media_type: header.media_type.clone(),
                    data: data.as_ref().into(),
                })?;
            }
            Record::Metadata(m) => out.write_metadata(m)?,
            // The data section is over: the summary is rebuilt by the writer.
            Record::DataEnd(_) | Record::Footer(_) => return Ok(ControlFlow::Break(())),
            _ => {}
        }
        match decoder.record(record)? {
            Some((_, Message::Diagnostics(d))) => last_step_t = (d.step, d.t),
            Some((_, Message::Status(s))) => last_status = Some(s),
            _ => {}
        }
        Ok(ControlFlow::Continue(()))
    })?;
    let tail = match tail {
        Tail::Stopped => Tail::Complete,
        t => t,
    };

    let (status, appended) = match last_status {
        Some(s) if s.status.is_terminal() => (s, false),
        _ => {
            let (step, t) = last_step_t;
            let status = StatusRecord {
                status: JobStatus::Failed,
                step,
                t,
                error: Some(reason.to_string()),
            };
            let channel = match status_channel {
                Some(c) => c,
                None => add_status_channel(&mut out)?,
            };
            let time = log_time(t).max(last_log_time);
            let json = serde_json::to_vec(&status).map_err(|e| format_error("status", e))?;
            out.write_to_known_channel(
                &MessageHeader {
                    channel_id: channel,
                    sequence: status_sequence,
                    log_time: time,
                    publish_time: time,
                },
                &json,
            )?;
            (status, true)
        }
    };
    out.finish()?;
    let file = out
        .into_inner()
        .into_inner()
        .map_err(|e| RecordError::Io(e.into_error()))?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(tmp, &path)?;
    std::fs::remove_file(partial)?;
    sync_dir(&path);
    Ok(Recovered {
        path,
        status,
        appended,
        messages,
        tail,
    })
}
