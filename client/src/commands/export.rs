//! `sph export`: a recording as ParaView files, one VTK XML file per frame and a `.pvd`.

use std::path::{Path, PathBuf};

use clap::Args;
use sph_runner::export::{self, DirSink, ExportError, Format, COLLECTION};

use super::Failure;

/// `sph export`'s arguments.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// An MCAP recording.
    pub recording: PathBuf,
    /// The per-frame files: `vtp` (PolyData) or `vtu` (UnstructuredGrid).
    #[arg(long, default_value = "vtp")]
    pub format: String,
    /// The directory to write into (created when missing; files of the same names are replaced).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Writes `args.recording`'s frames into `args.output` and prints the collection's path (or,
/// with `json`, `{"collection", "frames", "format"}`).
pub fn export(args: &ExportArgs, json: bool) -> Result<(), Failure> {
    let format: Format = args
        .format
        .parse()
        .map_err(|e| Failure::usage(format!("--format: {e}")))?;
    let (source, dir) = (&args.recording, &args.output);
    if !source.is_file() {
        return Err(Failure::usage(format!(
            "{}: no such recording file",
            source.display()
        )));
    }
    prepare_dir(dir)?;
    let exported =
        export::export(source, format, &mut DirSink(dir.clone())).map_err(|e| match e {
            ExportError::Recording(e) => Failure::failed(format!(
                "{}: not a readable recording: {e}",
                source.display()
            )),
            ExportError::Write(e) => Failure::failed(e.to_string()),
        })?;
    let collection = dir.join(COLLECTION);
    if json {
        let line = serde_json::json!({
            "collection": collection,
            "frames": exported.frames.len(),
            "format": format.extension(),
        });
        println!("{line}");
    } else {
        println!(
            "{} ({} frames, .{})",
            collection.display(),
            exported.frames.len(),
            format.extension()
        );
    }
    Ok(())
}

/// Makes `dir` (and its parents) unless it exists; something else under that name is refused.
fn prepare_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::usage(format!(
            "-o {}: exists and is not a directory",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| Failure::failed(format!("-o {}: {e}", dir.display())))
}
