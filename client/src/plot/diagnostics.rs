//! The top row of every figure: energies, the relative total-energy drift and the momenta
//! against time, from every step's diagnostics (decimated for drawing).

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_proto::DiagnosticsRecord;

use super::chart::{xy_chart, Panel, Series, Style, BLACK, BLUE, GREEN, PURPLE, RED};
use super::{decimate, MAX_LINE_POINTS};

/// A time series of the diagnostics, decimated.
fn series(
    label: &str,
    color: RGBColor,
    d: &[DiagnosticsRecord],
    y: impl Fn(&DiagnosticsRecord) -> f64,
) -> Series {
    let points: Vec<(f64, f64)> = d.iter().map(|r| (r.t, y(r))).collect();
    Series::new(
        label,
        color,
        Style::Line,
        decimate(&points, MAX_LINE_POINTS),
    )
}

/// Time series span their whole time axis.
fn panel<'a>(caption: &'a str, y_desc: &'a str) -> Panel<'a> {
    Panel {
        x_margin: 0.0,
        y_margin: 0.05,
        ..Panel::new(caption, "t", y_desc)
    }
}

/// The three panels side by side in `area`.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    let panels = area.split_evenly((1, 3));
    energy(&panels[0], d)?;
    drift(&panels[1], d)?;
    momentum(&panels[2], d)
}

fn energy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    let mut lines = vec![
        series("kinetic", RED, d, |r| r.kinetic_energy),
        series("internal", BLUE, d, |r| r.internal_energy),
    ];
    if d.iter().any(|r| r.potential_energy != 0.0) {
        lines.push(series("potential", GREEN, d, |r| r.potential_energy));
    }
    lines.push(series("total", BLACK, d, |r| r.total_energy));
    xy_chart(area, &panel("Energy", "energy"), &lines, None)
}

fn drift<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    let first = d[0];
    let lines = [series("total energy", BLACK, d, |r| {
        r.energy_drift_since(&first)
    })];
    xy_chart(
        area,
        &panel("Relative total-energy drift", "(E − E₀)/|E₀|"),
        &lines,
        None,
    )
}

fn momentum<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    type Component = fn(&DiagnosticsRecord) -> f64;
    let components: [(&str, RGBColor, Component); 3] = [
        ("p_x", RED, |r| r.momentum.x),
        ("p_y", BLUE, |r| r.momentum.y),
        ("p_z", GREEN, |r| r.momentum.z),
    ];
    let mut lines: Vec<Series> = components
        .iter()
        .filter(|(_, _, f)| d.iter().any(|r| f(r) != 0.0))
        .map(|&(label, color, f)| series(label, color, d, f))
        .collect();
    if lines.is_empty() {
        lines.push(series("p_x", RED, d, |r| r.momentum.x));
    }
    let norm = |r: &DiagnosticsRecord| {
        let l = r.angular_momentum;
        (l.x * l.x + l.y * l.y + l.z * l.z).sqrt()
    };
    let angular = d
        .iter()
        .any(|r| norm(r) != 0.0)
        .then(|| series("|L| (right axis)", PURPLE, d, norm));
    xy_chart(
        area,
        &panel("Momentum", "linear momentum"),
        &lines,
        angular.as_ref(),
    )
}
