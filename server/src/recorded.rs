//! A finished job's recording as stream messages (for `/stream` of a finished job, `/replay`
//! and `/diagnostics`), and the recovery of partial recordings at start-up. The one place that
//! reads MCAP, through `sph_runner::recording`.

use std::ops::ControlFlow;
use std::path::Path;

use anyhow::Context;
use sph_proto::{StatusRecord, StreamMessage};
use sph_runner::recording::{self, for_each_message, Message};

use crate::stream::{Item, Timed};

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

/// The recording's `/status` and `/diagnostics` messages in file order, which is the order a
/// live watcher received them in: `running`, every step, the terminal status.
pub fn messages(path: &Path) -> anyhow::Result<Vec<Timed>> {
    let mut out = Vec::new();
    for_each_message(path, |_, message| {
        let (t, message) = match message {
            Message::Diagnostics(d) => (d.t, StreamMessage::Diagnostics(d)),
            Message::Status(s) => (s.t, StreamMessage::Status(s)),
            Message::Case(_) | Message::Particles(_) | Message::Boundary(_) => {
                return ControlFlow::Continue(())
            }
        };
        out.push(Timed {
            t,
            item: Item::new(&message),
        });
        ControlFlow::Continue(())
    })
    .with_context(|| format!("reading {}", path.display()))?;
    Ok(out)
}
