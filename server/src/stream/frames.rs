//! The frames a job's hub knows of: every fluid frame's index, step, time and particle count
//! (a few bytes each, so `GET /frames` of a running job needs no file), and the newest frame
//! itself, so that the newest index is served from memory before the recorder flushes it.

use std::sync::Arc;

use sph_engine::Frame;
use sph_proto::FrameRecord;

#[derive(Default)]
pub(super) struct FrameLog {
    records: Vec<FrameRecord>,
    newest: Option<Arc<Frame<'static>>>,
}

impl std::fmt::Debug for FrameLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrameLog")
            .field("frames", &self.records.len())
            .field("newest", &self.newest.as_ref().map(|n| n.step))
            .finish()
    }
}

/// The newest frame of a running job, with its record.
#[derive(Debug, Clone)]
pub struct Newest {
    pub record: FrameRecord,
    pub frame: Arc<Frame<'static>>,
}

impl FrameLog {
    /// The frames a continued recording already holds (before this run's first).
    pub(super) fn preload(&mut self, records: Vec<FrameRecord>) {
        if self.records.is_empty() {
            self.records = records;
        }
    }

    /// Appends `frame` as the next index; its record.
    pub(super) fn push(&mut self, frame: Arc<Frame<'static>>) -> FrameRecord {
        let record = FrameRecord {
            index: self.records.len() as u64,
            step: frame.step,
            t: frame.t,
            particles: frame.rho.len() as u64,
        };
        self.records.push(record);
        self.newest = Some(frame);
        record
    }

    pub(super) fn records(&self) -> Vec<FrameRecord> {
        self.records.clone()
    }

    pub(super) fn len(&self) -> u64 {
        self.records.len() as u64
    }

    /// The newest frame this run recorded (none before its first, even after a preload).
    pub(super) fn newest(&self) -> Option<Newest> {
        let frame = self.newest.clone()?;
        let record = *self.records.last()?;
        Some(Newest { record, frame })
    }
}
