//! Recovery of the `.partial` recording a crash left behind.

use std::fs::File;
use std::io::BufWriter;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Record};
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::{JobStatus, StatusRecord};

use super::copy::copy_setup_record;
use super::decode::{format_error, Decoder};
use super::scan::scan_records;
use super::{Message, Tail};
use crate::recorder::{add_status_channel, final_path, sync_dir, write_options, RecordError};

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
        if let Record::Channel(c) = &record {
            if c.topic == layout::STATUS_TOPIC {
                status_channel = Some(c.id);
            }
        }
        let copied = copy_setup_record(&mut out, &record, None)?;
        match &record {
            _ if copied => {}
            Record::Message { header, data } => {
                out.write_to_known_channel(header, data)?;
                messages += 1;
                last_log_time = last_log_time.max(header.log_time);
                if Some(header.channel_id) == status_channel {
                    status_sequence = header.sequence.saturating_add(1);
                }
            }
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
