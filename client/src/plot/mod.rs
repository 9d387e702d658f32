//! `sph plot`: one figure of a run. The top row is the diagnostics against time (energies,
//! energy drift, momenta; [`diagnostics`]); below it, when the case declares a reference, the
//! run's final frame against that reference: the panels the runner computes for it
//! ([`sph_runner::reference::panels`], the same the dashboard shows), drawn by [`panels`].
//! Between the two, when the case has probes, one panel per probe ([`probes`]).
//!
//! The measurements are the engine's reference modules' (the same `sph run` reports), as the
//! runner built them from the case ([`sph_runner::reference::CaseReference`]). Drawn with
//! `plotters` into SVG or PNG (chosen by the output's extension). Text is laid out and
//! rasterised with `ab_glyph` from DejaVu Sans embedded in the binary
//! (`client/assets/DejaVuSans.ttf`, licence beside it), so plotting needs no system fonts.

mod chart;
mod diagnostics;
mod panels;
mod probes;

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, ProbesRecord};
use sph_runner::reference::panels::{panels_over, short, ReferencePanels};
use sph_runner::reference::CaseReference;

/// What one figure shows.
#[derive(Debug, Clone, Copy)]
pub struct PlotInput<'a> {
    /// The case name, shown in the title.
    pub title: &'a str,
    /// Every step's diagnostics (decimated for drawing).
    pub diagnostics: &'a [DiagnosticsRecord],
    /// The particle frames in time order (the recorded ones; the last is the final state).
    pub frames: &'a [Frame<'a>],
    /// The case's reference; with a non-empty final frame, adds the panels comparing the run
    /// with it.
    pub reference: Option<&'a CaseReference>,
    /// The probes' samples (`/probes`), drawn below the diagnostics: one panel per probe.
    pub probes: &'a [ProbesRecord],
}

/// Most points drawn per time-series line: longer series are reduced to the minimum and the
/// maximum of each of `MAX_LINE_POINTS / 2` buckets, which keeps spikes visible.
pub const MAX_LINE_POINTS: usize = 2000;

const WIDTH: u32 = 1500;
const TITLE_HEIGHT: u32 = 50;
const DIAGNOSTICS_HEIGHT: u32 = 400;

/// The family the embedded font is registered under; plotters' default text family.
const FAMILY: &str = "sans-serif";
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The figure's size in pixels (SVG user units): taller when it compares with a reference.
pub fn canvas_size(input: &PlotInput) -> (u32, u32) {
    size_with(comparison(input).as_ref(), input.probes)
}

fn size_with(comparison: Option<&ReferencePanels>, probes: &[ProbesRecord]) -> (u32, u32) {
    let comparison = comparison.map_or(0, panels::height);
    (
        WIDTH,
        TITLE_HEIGHT + DIAGNOSTICS_HEIGHT + probes::height(probes) + comparison,
    )
}

/// Draws `input` into `out`, an `.svg` or a `.png` file.
pub fn plot(input: &PlotInput, out: &Path) -> anyhow::Result<()> {
    let format = Format::of(out)?;
    if input.diagnostics.is_empty() {
        bail!("no diagnostics to plot");
    }
    register_font()?;
    let comparison = comparison(input);
    let size = size_with(comparison.as_ref(), input.probes);
    match format {
        Format::Svg => {
            let root = SVGBackend::new(out, size).into_drawing_area();
            draw(&root, input, comparison.as_ref())?;
            root.present().map_err(plotting)?;
        }
        Format::Png => {
            let root = BitMapBackend::new(out, size).into_drawing_area();
            draw(&root, input, comparison.as_ref())?;
            root.present().map_err(plotting)?;
        }
    }
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Png,
}

impl Format {
    fn of(path: &Path) -> anyhow::Result<Self> {
        let ext = path.extension().map(|e| e.to_string_lossy().to_string());
        match ext.as_deref().map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Self::Svg),
            Some("png") => Ok(Self::Png),
            Some(_) => bail!(
                "cannot plot to a .{} file: use .svg or .png",
                ext.unwrap_or_default()
            ),
            None => bail!("no file extension: use .svg or .png"),
        }
    }
}

/// Registers the embedded font as plotters' `sans-serif` (bold and italic fall back to it).
pub(crate) fn register_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded font could not be loaded"))
    }
}

fn plotting<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// The panels comparing the final frame with the reference, when there is something to
/// compare (a reference and a final frame with particles).
fn comparison(input: &PlotInput) -> Option<ReferencePanels> {
    input.frames.last().filter(|f| !f.x.is_empty())?;
    panels_over(input.reference?, input.frames)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    input: &PlotInput,
    comparison: Option<&ReferencePanels>,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plotting)?;
    let t = input
        .frames
        .last()
        .map(|f| f.t)
        .or_else(|| input.diagnostics.last().map(|d| d.t))
        .unwrap_or(0.0);
    let steps = input.diagnostics.last().map_or(0, |d| d.step);
    let (title, body) = root.split_vertically(TITLE_HEIGHT);
    let style = TextStyle::from((FAMILY, 26).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    title
        .draw_text(
            &format!("{} — t = {}, {steps} steps", input.title, short(t)),
            &style,
            (WIDTH as i32 / 2, TITLE_HEIGHT as i32 * 3 / 5),
        )
        .map_err(plotting)?;

    let (top, bottom) = body.split_vertically(DIAGNOSTICS_HEIGHT);
    diagnostics::draw(&top, input.diagnostics)?;
    let (probe_rows, bottom) = bottom.split_vertically(probes::height(input.probes));
    probes::draw(&probe_rows, input.probes)?;
    match comparison {
        Some(figure) => panels::draw(&bottom, figure),
        None => Ok(()),
    }
}

/// At most `max` points of `points` (taken as ordered in x): all of them if there are few
/// enough, else the first, the last, and the minimum and maximum (in y) of each of
/// `(max − 2) / 2` consecutive buckets, in their original order.
pub fn decimate(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let max = max.max(4);
    if points.len() <= max {
        return points.to_vec();
    }
    let inner = &points[1..points.len() - 1];
    let buckets = (max - 2) / 2;
    let size = inner.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(max);
    out.push(points[0]);
    for chunk in inner.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out.push(points[points.len() - 1]);
    out
}
