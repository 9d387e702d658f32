//! ParaView output: a recording as one VTK XML file per frame and a `.pvd` collection that
//! gives each file its time.
//!
//! [`export`] streams the recording ([`crate::recording::for_each_message`]), so it holds one
//! fluid frame and the latest wall frame at a time, never the whole recording. Each file holds
//! the fluid particles of a `/particles` frame followed by the wall particles of the latest
//! `/boundary` frame before it in the file (the recorder writes a frame's walls before its
//! fluid), told apart by the `kind` array ([`vtk_xml`] lists the arrays).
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
    let mut wall: Option<Frame> = None;
    let mut frames = Vec::new();
    let mut failed = None;
    for_each_message(recording, |_, message| {
        match message {
            Message::Boundary(frame) => wall = Some(frame),
            Message::Particles(fluid) => {
                let name = frame_file_name(frames.len(), format);
                let particles = vtk_xml::Particles {
                    fluid: &fluid,
                    wall: wall.as_ref(),
                };
                if let Err(e) = sink.file(&name, &mut |out| vtk_xml::write(out, format, &particles))
                {
                    failed = Some(e);
                    return ControlFlow::Break(());
                }
                frames.push((name, fluid.t));
            }
            Message::Case(_) | Message::Diagnostics(_) | Message::Status(_) => {}
        }
        ControlFlow::Continue(())
    })?;
    if let Some(e) = failed {
        return Err(ExportError::Write(e));
    }
    sink.file(COLLECTION, &mut |out| pvd::write(out, &frames))
        .map_err(ExportError::Write)?;
    Ok(Exported { frames })
}

#[cfg(test)]
mod tests;
