//! `sph plot`: draws a recording.

use std::path::Path;

use super::Failure;
use crate::plot::PlotInput;

pub fn plot(recording: &Path, output: &Path) -> Result<(), Failure> {
    let rec = sph_runner::recording::read(recording)
        .map_err(|e| Failure::failed(format!("{}: {e}", recording.display())))?;
    let case = rec
        .case_json
        .as_deref()
        .and_then(|j| sph_proto::parse_case(j, &Default::default()).ok());
    let title = case
        .as_ref()
        .map_or("recording".to_string(), |c| c.name.clone());
    let reference = case
        .as_ref()
        .and_then(|c| sph_runner::scene::reference_from_case(c).ok().flatten());
    let input = PlotInput {
        title: &title,
        diagnostics: &rec.diagnostics,
        final_frame: rec.frames.last(),
        shock_tube: reference.as_ref(),
    };
    crate::plot::plot(&input, output)
        .map_err(|e| Failure::failed(format!("{}: {e:#}", output.display())))?;
    println!("{}", output.display());
    Ok(())
}
