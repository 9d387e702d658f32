//! `sph plot`: draws a recording, or a case run on the fly.

use std::path::{Path, PathBuf};

use clap::Args;
use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, ProbesRecord};
use sph_runner::reference::CaseReference;
use sph_runner::{Observer, ObserverError};

use super::Failure;
use crate::plot::PlotInput;

/// `sph plot`'s arguments.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// An MCAP recording, or a case (.json) to run first (in memory, not recorded).
    pub recording: PathBuf,
    /// Output file, .svg or .png.
    #[arg(short, long, default_value = "plot.svg")]
    pub output: PathBuf,
}

/// Draws `source` — an MCAP recording, or a case (`.json`), which is run first without
/// recording — into `output`.
pub fn plot(source: &Path, output: &Path) -> Result<(), Failure> {
    let is_case = source
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let (case, reference, diagnostics, frames, probes) = if is_case {
        run_case(source)?
    } else {
        let rec = sph_runner::recording::read(source)
            .map_err(|e| Failure::failed(format!("{}: {e}", source.display())))?;
        let case = rec
            .case_json
            .as_deref()
            .and_then(|j| sph_proto::parse_case(j, &Default::default()).ok());
        let reference = case
            .as_ref()
            .and_then(sph_runner::reference::case_reference);
        (case, reference, rec.diagnostics, rec.frames, rec.probes)
    };
    let title = case
        .as_ref()
        .map_or("recording".to_string(), |c| c.name.clone());
    let input = PlotInput {
        title: &title,
        diagnostics: &diagnostics,
        frames: &frames,
        reference: reference.as_ref(),
        probes: &probes,
    };
    crate::plot::plot(&input, output)
        .map_err(|e| Failure::failed(format!("{}: {e:#}", output.display())))?;
    println!("{}", output.display());
    Ok(())
}

/// What a run hands the plot: every step's diagnostics and every frame.
#[derive(Debug, Default)]
struct Collect {
    diagnostics: Vec<DiagnosticsRecord>,
    frames: Vec<Frame<'static>>,
    probes: Vec<ProbesRecord>,
}

impl Observer for Collect {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.diagnostics.push(*d);
        Ok(())
    }
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames.push(f.to_owned_frame());
        Ok(())
    }
    fn on_probes(&mut self, r: &ProbesRecord) -> Result<(), ObserverError> {
        self.probes.push(r.clone());
        Ok(())
    }
}

/// The case, its reference (as the run built it), every step's diagnostics, every frame and
/// every probe sample.
type Run = (
    Option<sph_proto::Case>,
    Option<CaseReference>,
    Vec<DiagnosticsRecord>,
    Vec<Frame<'static>>,
    Vec<ProbesRecord>,
);

fn run_case(path: &Path) -> Result<Run, Failure> {
    let case = crate::load_case(path)?;
    for w in case.warnings() {
        eprintln!("warning: {w}");
    }
    let mut collect = Collect::default();
    let summary = sph_runner::run(&case, &mut collect)
        .map_err(|e| Failure::failed(format!("{}: run failed: {e}", case.name)))?;
    Ok((
        Some(case),
        summary.case_reference,
        collect.diagnostics,
        collect.frames,
        collect.probes,
    ))
}
