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

mod copy;
mod decode;
mod recover;
mod scan;

use std::ops::ControlFlow;
use std::path::Path;

use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, ProbesRecord, StatusRecord};

use crate::recorder::RecordError;

pub(crate) use copy::copy_setup_record;
pub use decode::frame_from_cloud;
pub(crate) use decode::{Decoder, Kind};
pub use recover::{recover, recover_partial, Recovered};
pub(crate) use scan::scan_file;
pub(crate) use scan::scan_records;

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
    pub frames: Vec<Frame<'static>>,
    /// `/boundary`, in file order.
    pub boundary: Vec<Frame<'static>>,
    /// `/probes`, in file order.
    pub probes: Vec<ProbesRecord>,
}

/// One decoded message of a recording.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// The case JSON, once, before the first message (from the attachment or metadata record).
    Case(String),
    Diagnostics(DiagnosticsRecord),
    Status(StatusRecord),
    Particles(Frame<'static>),
    Boundary(Frame<'static>),
    Probes(ProbesRecord),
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
/// five topics (others are skipped) and once for the case. Returns [`Tail::Complete`], or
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
            Message::Probes(p) => r.probes.push(p),
        }
        ControlFlow::Continue(())
    })?;
    Ok(r)
}
