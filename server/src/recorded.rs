//! The recovery of partial recordings at start-up, through `sph_runner::recording`. Requests
//! read recordings through [`crate::stream::reader`], chunk by chunk.

use std::path::Path;

use anyhow::Context;
use sph_proto::StatusRecord;
use sph_runner::recording;

/// Turns a `recording.mcap.partial` left by a crash into a readable `recording.mcap`, ending
/// with a `failed` status whose error is `reason` (at the last recorded step) unless the
/// partial already ended with a terminal status. Returns the recording's final status.
pub fn recover(partial: &Path, reason: &str) -> anyhow::Result<StatusRecord> {
    let recovered = recording::recover(partial, reason)
        .with_context(|| format!("recovering {}", partial.display()))?;
    tracing::info!(
        messages = recovered.messages,
        appended = recovered.appended,
        tail = ?recovered.tail,
        "recording recovered"
    );
    Ok(recovered.status)
}
