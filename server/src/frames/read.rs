//! Frames read back from a job's recording: streamed in file order with the runner's reader,
//! each point cloud decoded and dropped in turn, so a read holds one frame (two, briefly, for
//! the last) whatever the recording's length.

use std::ops::ControlFlow;
use std::path::PathBuf;

use sph_engine::Frame;
use sph_proto::FrameRecord;
use sph_runner::recorder::RecordError;
use sph_runner::recording::{for_each_message, for_each_message_lenient, Message, Tail};

/// Which frames: the fluid particles (`/particles`) or the walls (`/boundary`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    Fluid,
    Boundary,
}

impl FrameKind {
    pub fn from_name(name: &str) -> Option<FrameKind> {
        match name {
            "fluid" => Some(FrameKind::Fluid),
            "boundary" => Some(FrameKind::Boundary),
            _ => None,
        }
    }

    /// The frame of `message`, if it is one of this kind.
    fn of(self, message: Message) -> Option<Frame<'static>> {
        match (self, message) {
            (FrameKind::Fluid, Message::Particles(f))
            | (FrameKind::Boundary, Message::Boundary(f)) => Some(f),
            _ => None,
        }
    }
}

/// A recording to read: a finished one strictly (an error where it is damaged), a `.partial`
/// leniently (up to its last complete chunk).
#[derive(Debug, Clone)]
pub struct Source {
    pub path: PathBuf,
    pub lenient: bool,
}

impl Source {
    fn each_frame(
        &self,
        kind: FrameKind,
        mut f: impl FnMut(u64, Frame<'static>) -> ControlFlow<()>,
    ) -> Result<Tail, RecordError> {
        let mut index = 0;
        let mut on = |_, message| match kind.of(message) {
            Some(frame) => {
                let flow = f(index, frame);
                index += 1;
                flow
            }
            None => ControlFlow::Continue(()),
        };
        if self.lenient {
            for_each_message_lenient(&self.path, on)
        } else {
            for_each_message(&self.path, &mut on)
        }
    }
}

/// Which frame of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wanted {
    Index(u64),
    Last,
}

/// The index, step, time and particle count of every frame of `kind` in `source`.
pub fn list(source: &Source, kind: FrameKind) -> Result<Vec<FrameRecord>, RecordError> {
    let mut records = Vec::new();
    source.each_frame(kind, |index, frame| {
        records.push(FrameRecord {
            index,
            step: frame.step,
            t: frame.t,
            particles: frame.rho.len() as u64,
        });
        ControlFlow::Continue(())
    })?;
    Ok(records)
}

/// What [`find`] found.
#[derive(Debug)]
pub enum Found {
    Frame {
        index: u64,
        frame: Frame<'static>,
    },
    /// The recording (as far as it reads) has no such frame: it has `count` of that kind.
    Missing {
        count: u64,
    },
}

/// The frame `wanted` of `kind` in `source`. The read stops at the frame asked for.
pub fn find(source: &Source, kind: FrameKind, wanted: Wanted) -> Result<Found, RecordError> {
    let mut found = None;
    let mut count = 0;
    source.each_frame(kind, |index, frame| {
        count = index + 1;
        pick(wanted, &mut found, index, frame)
    })?;
    Ok(match found {
        Some((index, frame)) => Found::Frame { index, frame },
        None => Found::Missing { count },
    })
}

fn pick(
    wanted: Wanted,
    found: &mut Option<(u64, Frame<'static>)>,
    index: u64,
    frame: Frame<'static>,
) -> ControlFlow<()> {
    match wanted {
        Wanted::Index(k) if index == k => {
            *found = Some((index, frame));
            ControlFlow::Break(())
        }
        Wanted::Index(_) => ControlFlow::Continue(()),
        Wanted::Last => {
            *found = Some((index, frame));
            ControlFlow::Continue(())
        }
    }
}
