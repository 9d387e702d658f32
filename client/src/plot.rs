//! `sph plot`: one figure of a run — energies, energy drift and momenta against time, and, for a
//! shock tube, the final profiles along the tube against the exact Riemann solution.
//!
//! Drawn with `plotters` into SVG or PNG (chosen by the output's extension). Text is laid out
//! and rasterised with `ab_glyph` from DejaVu Sans embedded in the binary
//! (`client/assets/DejaVuSans.ttf`, licence beside it), so plotting needs no system fonts.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use sph_engine::reference::ShockTube;
use sph_engine::Frame;
use sph_proto::DiagnosticsRecord;

/// What one figure shows.
#[derive(Debug, Clone, Copy)]
pub struct PlotInput<'a> {
    /// The case name, shown in the title.
    pub title: &'a str,
    /// Every step's diagnostics (decimated for drawing).
    pub diagnostics: &'a [DiagnosticsRecord],
    /// The last particle frame.
    pub final_frame: Option<&'a Frame>,
    /// The exact solution; with `final_frame`, adds the four profile panels.
    pub shock_tube: Option<&'a ShockTube>,
}

/// Most points drawn per time-series line: longer series are reduced to the minimum and the
/// maximum of each of `MAX_LINE_POINTS / 2` buckets, which keeps spikes visible.
pub const MAX_LINE_POINTS: usize = 2000;
/// Most particles drawn per profile panel (every k-th particle beyond that).
pub const MAX_PROFILE_PARTICLES: usize = 20_000;
/// Samples of the exact solution across the tube.
const EXACT_SAMPLES: usize = 2000;

const WIDTH: u32 = 1500;
const TITLE_HEIGHT: u32 = 50;
const DIAGNOSTICS_HEIGHT: u32 = 400;
const PROFILES_HEIGHT: u32 = 760;

/// The family the embedded font is registered under; plotters' default text family.
const FAMILY: &str = "sans-serif";
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The figure's size in pixels (SVG user units): taller when it has the profile panels.
pub fn canvas_size(input: &PlotInput) -> (u32, u32) {
    let profiles = if has_profiles(input) {
        PROFILES_HEIGHT
    } else {
        0
    };
    (WIDTH, TITLE_HEIGHT + DIAGNOSTICS_HEIGHT + profiles)
}

/// Draws `input` into `out`, an `.svg` or a `.png` file.
pub fn plot(input: &PlotInput, out: &Path) -> anyhow::Result<()> {
    let format = Format::of(out)?;
    if input.diagnostics.is_empty() {
        bail!("no diagnostics to plot");
    }
    register_font()?;
    let size = canvas_size(input);
    match format {
        Format::Svg => {
            let root = SVGBackend::new(out, size).into_drawing_area();
            draw(&root, input)?;
            root.present().map_err(plotting)?;
        }
        Format::Png => {
            let root = BitMapBackend::new(out, size).into_drawing_area();
            draw(&root, input)?;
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

fn has_profiles(input: &PlotInput) -> bool {
    input.shock_tube.is_some() && input.final_frame.is_some_and(|f| !f.x.is_empty())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    input: &PlotInput,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plotting)?;
    let t = input
        .final_frame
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

    let (diagnostics, profiles) = body.split_vertically(DIAGNOSTICS_HEIGHT);
    let panels = diagnostics.split_evenly((1, 3));
    energy_panel(&panels[0], input.diagnostics)?;
    drift_panel(&panels[1], input.diagnostics)?;
    momentum_panel(&panels[2], input.diagnostics)?;

    if let (Some(tube), Some(frame)) = (input.shock_tube, input.final_frame) {
        if !frame.x.is_empty() {
            profile_panels(&profiles, tube, frame)?;
        }
    }
    Ok(())
}

/// One line of a panel.
struct Line {
    label: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

impl Line {
    fn series(
        label: &str,
        color: RGBColor,
        d: &[DiagnosticsRecord],
        y: impl Fn(&DiagnosticsRecord) -> f64,
    ) -> Self {
        let points: Vec<(f64, f64)> = d.iter().map(|r| (r.t, y(r))).collect();
        Self {
            label: label.to_string(),
            color,
            points: decimate(&points, MAX_LINE_POINTS),
        }
    }
}

const KINETIC: RGBColor = RGBColor(214, 39, 40);
const INTERNAL: RGBColor = RGBColor(31, 119, 180);
const POTENTIAL: RGBColor = RGBColor(44, 160, 44);
const TOTAL: RGBColor = RGBColor(0, 0, 0);
const ANGULAR: RGBColor = RGBColor(148, 103, 189);
const PARTICLES: RGBColor = RGBColor(31, 119, 180);
const EXACT: RGBColor = RGBColor(214, 39, 40);

fn energy_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    let mut lines = vec![
        Line::series("kinetic", KINETIC, d, |r| r.kinetic_energy),
        Line::series("internal", INTERNAL, d, |r| r.internal_energy),
    ];
    if d.iter().any(|r| r.potential_energy != 0.0) {
        lines.push(Line::series("potential", POTENTIAL, d, |r| {
            r.potential_energy
        }));
    }
    lines.push(Line::series("total", TOTAL, d, |r| r.total_energy));
    line_chart(area, "Energy", "t", "energy", &lines, None)
}

fn drift_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    let first = d[0];
    let lines = [Line::series("total energy", TOTAL, d, |r| {
        r.energy_drift_since(&first)
    })];
    line_chart(
        area,
        "Relative total-energy drift",
        "t",
        "(E − E₀)/|E₀|",
        &lines,
        None,
    )
}

fn momentum_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &[DiagnosticsRecord],
) -> anyhow::Result<()> {
    type Component = fn(&DiagnosticsRecord) -> f64;
    let components: [(&str, RGBColor, Component); 3] = [
        ("p_x", KINETIC, |r| r.momentum.x),
        ("p_y", INTERNAL, |r| r.momentum.y),
        ("p_z", POTENTIAL, |r| r.momentum.z),
    ];
    let mut lines: Vec<Line> = components
        .iter()
        .filter(|(_, _, f)| d.iter().any(|r| f(r) != 0.0))
        .map(|&(label, color, f)| Line::series(label, color, d, f))
        .collect();
    if lines.is_empty() {
        lines.push(Line::series("p_x", KINETIC, d, |r| r.momentum.x));
    }
    let norm = |r: &DiagnosticsRecord| {
        let l = r.angular_momentum;
        (l.x * l.x + l.y * l.y + l.z * l.z).sqrt()
    };
    let angular = d
        .iter()
        .any(|r| norm(r) != 0.0)
        .then(|| Line::series("|L| (right axis)", ANGULAR, d, norm));
    line_chart(
        area,
        "Momentum",
        "t",
        "linear momentum",
        &lines,
        angular.as_ref(),
    )
}

/// A panel of lines against one x axis, with an optional line on a secondary (right) y axis.
fn line_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[Line],
    secondary: Option<&Line>,
) -> anyhow::Result<()> {
    let all = lines.iter().flat_map(|l| l.points.iter());
    let x = padded(bounds(all.clone().map(|p| p.0)), 0.0);
    let y = padded(bounds(all.map(|p| p.1)), 0.05);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, (FAMILY, 18))
        .margin(10)
        .margin_right(if secondary.is_some() { 10 } else { 25 })
        .x_label_area_size(40)
        .y_label_area_size(80)
        .right_y_label_area_size(if secondary.is_some() { 80 } else { 0 });
    let chart = builder
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(plotting)?;
    let mut occupied = Vec::new();
    for line in lines {
        trace(&line.points, x, y, &mut occupied);
    }
    let mut labels: Vec<&str> = lines.iter().map(|l| l.label.as_str()).collect();
    let Some(second) = secondary else {
        let mut chart = chart;
        mesh(&mut chart, (x_desc, 6), (y_desc, 6))?;
        for line in lines {
            draw_line(&mut chart, line)?;
        }
        let position = legend_position(chart.plotting_area().dim_in_pixel(), &labels, &occupied);
        return legend(&mut chart, position);
    };
    // The secondary axis takes the right label area only once set, so it comes before the mesh.
    let s = padded(bounds(second.points.iter().map(|p| p.1)), 0.05);
    let mut chart = chart.set_secondary_coord(x.0..x.1, s.0..s.1);
    mesh(&mut chart, (x_desc, 6), (y_desc, 6))?;
    let sf = formatter(s.0, s.1, 6);
    chart
        .configure_secondary_axes()
        .y_desc("|L|")
        .y_labels(6)
        .y_label_formatter(&sf)
        .axis_desc_style((FAMILY, 15))
        .label_style((FAMILY, 13))
        .draw()
        .map_err(plotting)?;
    for line in lines {
        draw_line(&mut chart, line)?;
    }
    let color = second.color;
    chart
        .draw_secondary_series(DashedLineSeries::new(
            second.points.iter().copied(),
            6,
            4,
            color.stroke_width(2),
        ))
        .map_err(plotting)?
        .label(&second.label)
        .legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (9, 0)], color.stroke_width(2))
                + PathElement::new(vec![(13, 0), (22, 0)], color.stroke_width(2))
        });
    trace(&second.points, x, s, &mut occupied);
    labels.push(&second.label);
    let position = legend_position(chart.plotting_area().dim_in_pixel(), &labels, &occupied);
    legend(&mut chart, position)
}

/// Axis labels, tick labels and grid of a panel; `(description, tick count)` per axis.
fn mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    (x_desc, x_ticks): (&str, usize),
    (y_desc, y_ticks): (&str, usize),
) -> anyhow::Result<()> {
    let (x, y) = (chart.x_range(), chart.y_range());
    let xf = formatter(x.start, x.end, x_ticks);
    let yf = formatter(y.start, y.end, y_ticks);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .axis_desc_style((FAMILY, 15))
        .label_style((FAMILY, 13))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(plotting)
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    line: &Line,
) -> anyhow::Result<()> {
    let color = line.color;
    chart
        .draw_series(LineSeries::new(
            line.points.iter().copied(),
            color.stroke_width(2),
        ))
        .map_err(plotting)?
        .label(&line.label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2)));
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> anyhow::Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FAMILY, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(plotting)
}

/// The four final profiles along the tube axis, particles as dots and the exact solution as a
/// line, in a 2×2 grid.
fn profile_panels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    tube: &ShockTube,
    frame: &Frame,
) -> anyhow::Result<()> {
    let (ax, t, gamma) = (tube.axis, frame.t, tube.exact.gamma());
    let n = frame.x.len();
    let stride = n.div_ceil(MAX_PROFILE_PARTICLES).max(1);
    let shown: Vec<usize> = (0..n).step_by(stride).collect();
    let (x0, x1) = bounds(frame.x.iter().map(|x| x[ax]));
    let (x0, x1) = padded((x0, x1), 0.0);
    let xs: Vec<f64> = (0..EXACT_SAMPLES)
        .map(|k| x0 + (x1 - x0) * k as f64 / (EXACT_SAMPLES - 1) as f64)
        .collect();
    let exact: Vec<_> = xs
        .iter()
        .map(|&x| tube.exact.at(x, t, tube.diaphragm))
        .collect();
    let axis = ["x", "y", "z"].get(ax).copied().unwrap_or("x");
    let particles_label = if stride > 1 {
        format!("particles (1 in {stride})")
    } else {
        "particles".to_string()
    };
    type Quantity<'q> = (
        &'q str,
        &'q str,
        Box<dyn Fn(usize) -> f64 + 'q>,
        Box<dyn Fn(usize) -> f64 + 'q>,
    );
    let quantities: [Quantity; 4] = [
        (
            "Density",
            "ρ",
            Box::new(|i| frame.rho[i]),
            Box::new(|k| exact[k].density),
        ),
        (
            "Velocity",
            "v",
            Box::new(|i| frame.v[i][ax]),
            Box::new(|k| exact[k].velocity),
        ),
        (
            "Pressure",
            "P",
            Box::new(|i| frame.p[i]),
            Box::new(|k| exact[k].pressure),
        ),
        (
            "Specific internal energy",
            "u",
            Box::new(|i| frame.u[i]),
            Box::new(|k| exact[k].internal_energy(gamma)),
        ),
    ];
    let panels = area.split_evenly((2, 2));
    for (panel, (name, symbol, particle, exact_at)) in panels.iter().zip(quantities.iter()) {
        let dots: Vec<(f64, f64)> = shown
            .iter()
            .map(|&i| (frame.x[i][ax], particle(i)))
            .collect();
        let line: Vec<(f64, f64)> = xs
            .iter()
            .enumerate()
            .map(|(k, &x)| (x, exact_at(k)))
            .collect();
        let (y0, y1) = padded(bounds(dots.iter().chain(line.iter()).map(|p| p.1)), 0.08);
        let caption = format!("{name} {symbol} along {axis} at t = {}", short(t));
        let mut chart = ChartBuilder::on(panel)
            .caption(caption, (FAMILY, 18))
            .margin(10)
            .margin_right(25)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plotting)?;
        mesh(&mut chart, (axis, 8), (symbol, 6))?;
        let dot = PARTICLES.mix(0.6).filled();
        chart
            .draw_series(dots.iter().map(|&p| Circle::new(p, 2, dot)))
            .map_err(plotting)?
            .label(&particles_label)
            .legend(move |(x, y)| Circle::new((x + 11, y), 3, dot));
        chart
            .draw_series(LineSeries::new(line.iter().copied(), EXACT.stroke_width(2)))
            .map_err(plotting)?
            .label("exact (Riemann)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], EXACT.stroke_width(2)));
        let mut occupied = Vec::new();
        trace(&line, (x0, x1), (y0, y1), &mut occupied);
        occupied.extend(dots.iter().map(|&p| normalised(p, (x0, x1), (y0, y1))));
        let labels = [particles_label.as_str(), "exact (Riemann)"];
        let position = legend_position(chart.plotting_area().dim_in_pixel(), &labels, &occupied);
        legend(&mut chart, position)?;
    }
    Ok(())
}

/// `p` in the unit square of the plotting area (0, 0 bottom left).
fn normalised(p: (f64, f64), (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> (f64, f64) {
    ((p.0 - x0) / (x1 - x0), (p.1 - y0) / (y1 - y0))
}

/// Appends points along the polyline `points`, normalised, no further apart than 1/100 of the
/// plotting area, so a legend box crossed by a long segment is seen as occupied.
fn trace(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64), out: &mut Vec<(f64, f64)>) {
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        let q = normalised(p, x, y);
        if let Some(a) = prev {
            let steps = ((q.0 - a.0).hypot(q.1 - a.1) * 100.0)
                .ceil()
                .clamp(1.0, 200.0) as usize;
            for k in 1..steps {
                let f = k as f64 / steps as f64;
                out.push((a.0 + f * (q.0 - a.0), a.1 + f * (q.1 - a.1)));
            }
        }
        out.push(q);
        prev = Some(q);
    }
}

/// Where the legend of `labels` covers the fewest of the `occupied` points (normalised to the
/// plotting area, whose size in pixels is `area`); ties go to the earlier of upper right, upper
/// left, lower right, lower left, then the middles.
fn legend_position(
    area: (u32, u32),
    labels: &[&str],
    occupied: &[(f64, f64)],
) -> SeriesLabelPosition {
    use SeriesLabelPosition as P;
    // The box as plotters lays it out for 13 px text: swatch, margins and the labels.
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    let (w, h) = (
        (chars * 7.5 + 60.0) / area.0.max(1) as f64,
        (labels.len() as f64 * 17.0 + 25.0) / area.1.max(1) as f64,
    );
    let candidates = [
        (P::UpperRight, (1.0 - w, 1.0), (1.0 - h, 1.0)),
        (P::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (P::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (P::LowerLeft, (0.0, w), (0.0, h)),
        (
            P::MiddleRight,
            (1.0 - w, 1.0),
            (0.5 - h / 2.0, 0.5 + h / 2.0),
        ),
        (P::MiddleLeft, (0.0, w), (0.5 - h / 2.0, 0.5 + h / 2.0)),
        (
            P::UpperMiddle,
            (0.5 - w / 2.0, 0.5 + w / 2.0),
            (1.0 - h, 1.0),
        ),
        (P::LowerMiddle, (0.5 - w / 2.0, 0.5 + w / 2.0), (0.0, h)),
    ];
    let covered = |(x0, x1): (f64, f64), (y0, y1): (f64, f64)| {
        occupied
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1)
            .count()
    };
    let mut best = (P::UpperRight, usize::MAX);
    for (position, x, y) in candidates {
        let n = covered(x, y);
        if n < best.1 {
            best = (position, n);
        }
    }
    best.0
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

/// The smallest and largest finite value (`(0, 0)` if there is none).
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// `(lo, hi)` widened by `margin` of its span, or to a visible width if it is (nearly) a point.
fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    let scale = lo.abs().max(hi.abs());
    let span = hi - lo;
    if span <= 1e-12 * scale || span == 0.0 {
        let mid = 0.5 * (lo + hi);
        let half = if scale > 0.0 { 0.05 * scale } else { 1.0 };
        return (mid - half, mid + half);
    }
    (lo - margin * span, hi + margin * span)
}

/// Tick labels for an axis from `lo` to `hi` with at most `ticks` ticks: fixed notation with
/// the decimals the tick spacing needs for moderate magnitudes, scientific otherwise.
fn formatter(lo: f64, hi: f64, ticks: usize) -> impl Fn(&f64) -> String {
    let scale = lo.abs().max(hi.abs());
    let step = tick_step(lo, hi, ticks);
    let scientific = !(1e-3..1e4).contains(&scale);
    let decimals = if scientific {
        scale.log10().floor() - step.log10().floor()
    } else {
        -step.log10().floor()
    };
    let decimals = decimals.clamp(0.0, 8.0) as usize;
    move |v: &f64| {
        if v.abs() <= 1e-9 * step {
            "0".to_string()
        } else if scientific {
            format!("{v:.decimals$e}")
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// The tick spacing plotters picks for at most `ticks` ticks on `lo..hi`: the smallest of
/// 1, 2 or 5 × 10ᵏ, going down from the decade above the span, that still gives no more ticks.
fn tick_step(lo: f64, hi: f64, ticks: usize) -> f64 {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return 1.0;
    }
    let count = |step: f64| ((hi / step).floor() - (lo / step).ceil() + 1.0).max(0.0) as usize;
    let mut step = 10f64.powf(span.log10().floor() + 1.0);
    for _ in 0..60 {
        let smaller = [step / 2.0, step / 5.0, step / 10.0]
            .into_iter()
            .take_while(|&s| count(s) <= ticks)
            .last();
        match smaller {
            Some(s) if s == step / 10.0 => step = s,
            Some(s) => return s,
            None => return step,
        }
    }
    step
}

/// A time for a title: at most four decimals, no trailing zeros.
fn short(t: f64) -> String {
    let s = format!("{t:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".to_string()
    } else {
        s.to_string()
    }
}
