//! Copying a recording's records other than messages (schemas, channels, the case attachment
//! and metadata) into a new file: what recovery (`recover.rs`) and a continued recording
//! (`recorder/resume.rs`) both do before they copy the messages they keep.

use mcap::records::Record;
use sph_proto::mcap_layout as layout;

use crate::recorder::{McapWriter, RecordError};

/// Copies `record` into `out` if it is a schema, a channel, an attachment or metadata, and says
/// whether it was; with `case`, the case attachment and metadata hold that case instead.
pub(crate) fn copy_setup_record(
    out: &mut McapWriter,
    record: &Record<'_>,
    case: Option<&str>,
) -> Result<bool, RecordError> {
    match record {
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
        }
        Record::Attachment { header, data, .. } => {
            let replaced = case.filter(|_| header.name == layout::CASE_ATTACHMENT);
            out.attach(&mcap::Attachment {
                log_time: header.log_time,
                create_time: header.create_time,
                name: header.name.clone(),
                media_type: header.media_type.clone(),
                data: match replaced {
                    Some(json) => json.as_bytes().into(),
                    None => data.as_ref().into(),
                },
            })?;
        }
        Record::Metadata(m) => match case.filter(|_| m.name == layout::CASE_METADATA) {
            Some(json) => out.write_metadata(&mcap::records::Metadata {
                name: m.name.clone(),
                metadata: std::collections::BTreeMap::from([(
                    "json".to_string(),
                    json.to_string(),
                )]),
            })?,
            None => out.write_metadata(m)?,
        },
        _ => return Ok(false),
    }
    Ok(true)
}
