//! ParaView output: a recording as one VTK XML file per frame and a `.pvd` collection that
//! gives each file its time.
//!
//! [`export`] streams the recording ([`crate::recording::for_each_message`]), so it holds one
//! fluid frame or two and the latest wall frame at a time, never the whole recording. Each file
//! holds the fluid particles of a `/particles` frame followed by the wall particles of the
//! latest `/boundary` frame at or before its time, told apart by the `kind` array ([`vtk_xml`]
//! lists the arrays).
//!
//! Files go to a [`Sink`]: a directory for `sph export`, a zip archive for sphd's
//! `GET /v1/jobs/{id}/export`, so both produce the same bytes.

mod pvd;
pub mod vtk_xml;

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use sph_engine::Frame;

use crate::recorder::RecordError;
use crate::recording::{for_each_message, Message};

/// The VTK XML flavour of the per-frame files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `PolyData` with one vertex per particle (`.vtp`).
    Vtp,
    /// `UnstructuredGrid` of `VTK_VERTEX` cells (`.vtu`).
    Vtu,
}

impl Format {
    /// The file extension, which is also the format's name.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Vtp => "vtp",
            Format::Vtu => "vtu",
        }
    }
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "vtp" => Ok(Format::Vtp),
            "vtu" => Ok(Format::Vtu),
            _ => Err(format!("unknown format {s:?}: expected \"vtp\" or \"vtu\"")),
        }
    }
}

/// The collection's file name, in the same folder as the frames.
pub const COLLECTION: &str = "frames.pvd";

/// The name of frame `index`'s file.
pub fn frame_file_name(index: usize, format: Format) -> String {
    format!("frame_{index:06}.{}", format.extension())
}

/// Where exported files go.
pub trait Sink {
    /// Creates the file `name` and has `body` write its contents.
    fn file(
        &mut self,
        name: &str,
        body: &mut dyn FnMut(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()>;
}

/// A [`Sink`] writing into an existing directory (files of the same names are replaced).
#[derive(Debug)]
pub struct DirSink(pub PathBuf);

impl Sink for DirSink {
    fn file(
        &mut self,
        name: &str,
        body: &mut dyn FnMut(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()> {
        let path = self.0.join(name);
        let with_path = |e: io::Error| io::Error::new(e.kind(), format!("{}: {e}", path.display()));
        let mut out = BufWriter::new(File::create(&path).map_err(with_path)?);
        body(&mut out).map_err(with_path)?;
        out.into_inner()
            .map_err(|e| with_path(e.into_error()))?
            .sync_all()
            .map_err(with_path)
    }
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The recording could not be read (missing, not a recording, corrupt).
    #[error("{0}")]
    Recording(#[from] RecordError),
    /// An exported file could not be written.
    #[error("{0}")]
    Write(io::Error),
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// Each frame's file name and time, in order (as the collection lists them).
    pub frames: Vec<(String, f64)>,
}

/// Exports the recording at `recording` into `sink`: one file per `/particles` frame, then
/// [`COLLECTION`].
pub fn export(
    recording: &Path,
    format: Format,
    sink: &mut dyn Sink,
) -> Result<Exported, ExportError> {
    let mut out = Writer {
        format,
        sink,
        wall: None,
        pending: None,
        frames: Vec::new(),
        failed: None,
    };
    for_each_message(recording, |_, message| {
        let written = match message {
            Message::Boundary(wall) => out.wall(wall),
            Message::Particles(fluid) => out.fluid(fluid),
            Message::Case(_)
            | Message::Diagnostics(_)
            | Message::Status(_)
            | Message::Probes(_) => Ok(()),
        };
        match written {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                out.failed = Some(e);
                ControlFlow::Break(())
            }
        }
    })?;
    if let Some(e) = out.failed.take() {
        return Err(ExportError::Write(e));
    }
    out.flush().map_err(ExportError::Write)?;
    let frames = out.frames;
    out.sink
        .file(COLLECTION, &mut |w| pvd::write(w, &frames))
        .map_err(ExportError::Write)?;
    Ok(Exported { frames })
}

/// The export's state while streaming. The runner records a step's walls after its fluid
/// frame, so a fluid frame waits (`pending`) until the next message shows whether walls of
/// its time follow.
struct Writer<'s> {
    format: Format,
    sink: &'s mut dyn Sink,
    /// The latest `/boundary` frame so far.
    wall: Option<Frame<'static>>,
    pending: Option<Frame<'static>>,
    frames: Vec<(String, f64)>,
    failed: Option<io::Error>,
}

impl Writer<'_> {
    fn wall(&mut self, wall: Frame<'static>) -> io::Result<()> {
        // Walls of a later time are not the pending frame's.
        if self.pending.as_ref().is_some_and(|f| wall.t > f.t) {
            self.flush()?;
        }
        self.wall = Some(wall);
        Ok(())
    }

    fn fluid(&mut self, fluid: Frame<'static>) -> io::Result<()> {
        self.flush()?;
        self.pending = Some(fluid);
        Ok(())
    }

    /// Writes the pending frame, if any, with the latest walls.
    fn flush(&mut self) -> io::Result<()> {
        let Some(fluid) = self.pending.take() else {
            return Ok(());
        };
        let name = frame_file_name(self.frames.len(), self.format);
        let particles = vtk_xml::Particles {
            fluid: &fluid,
            wall: self.wall.as_ref(),
        };
        let format = self.format;
        self.sink
            .file(&name, &mut |out| vtk_xml::write(out, format, &particles))?;
        self.frames.push((name, fluid.t));
        Ok(())
    }
}

#[cfg(test)]
mod tests;
