//! Raw MCAP records into [`Message`]s: the five topics' channels, the case, and point clouds
//! into frames.

use std::collections::HashMap;

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::PointCloud;
use foxglove::Decode;
use mcap::records::{MessageHeader, Record};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::DiagnosticsRecord;

use super::Message;
use crate::recorder::RecordError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Diagnostics,
    Status,
    Particles,
    Boundary,
    Probes,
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

pub(super) fn format_error(what: &str, e: impl std::fmt::Display) -> RecordError {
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
                    layout::PROBES_TOPIC => (Kind::Probes, "json"),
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
            Some(Kind::Probes) => Message::Probes(
                serde_json::from_slice(data).map_err(|e| format_error("/probes", e))?,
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
pub fn frame_from_cloud(cloud: &PointCloud, step: u64) -> Result<Frame<'static>, RecordError> {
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
    let scalar = |k: usize| (0..n).map(|i| value(i, k)).collect();
    Ok(Frame {
        step,
        t,
        x: (0..n)
            .map(|i| [value(i, 0), value(i, 1), value(i, 2)])
            .collect(),
        v: (0..n)
            .map(|i| [value(i, 3), value(i, 4), value(i, 5)])
            .collect(),
        rho: scalar(6),
        p: scalar(7),
        u: scalar(8),
        h: scalar(9),
        m: scalar(10),
    })
}
