//! The recorder's flusher thread: a chunk never waits in memory longer than [`FLUSH_INTERVAL`].

use std::fs::File;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Instant;

use super::{McapWriter, RecordError, FLUSH_INTERVAL};

/// What the job thread and the flusher share.
pub(super) struct State {
    /// `None` once taken by `finish` or after a failed flush.
    pub(super) writer: Option<McapWriter>,
    /// Messages were written since the last flush.
    pub(super) dirty: bool,
    pub(super) last_flush: Instant,
    pub(super) stop: bool,
    /// A failure of the flusher, reported by the next call of the recorder.
    pub(super) error: Option<RecordError>,
}

pub(super) struct Shared {
    pub(super) state: Mutex<State>,
    pub(super) wake: Condvar,
}

impl Shared {
    pub(super) fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Finishes the open chunk whenever data has waited [`FLUSH_INTERVAL`], then syncs the file
/// without holding the lock.
pub(super) fn flusher(shared: Arc<Shared>, file: File) {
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
