//! The drawing every panel shares: series of lines, dots and markers on one pair of axes (and
//! an optional secondary y axis), tick labels that fit the range, and a legend placed where it
//! covers the fewest points.

use plotters::coord::Shift;
use plotters::prelude::*;

use sph_runner::reference::panels::{self as palette, bounds, padded, Colour};

use super::{plotting, FAMILY};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Style {
    Line,
    /// Filled dots of this radius, translucent: many particles.
    Dots(u32),
    /// Hollow squares of this half-width: measurements and tabulated values.
    Squares(u32),
    /// A line through filled dots of this radius: a measured series.
    LineDots(u32),
}

/// One series of a panel.
pub(super) struct Series {
    pub label: String,
    pub color: RGBColor,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Drawn without a legend entry (the legend names the kind once).
    pub unlabelled: bool,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        color: RGBColor,
        style: Style,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            color,
            points,
            style,
            unlabelled: false,
        }
    }

    /// The same series without a legend entry.
    pub fn unlabelled(mut self) -> Self {
        self.unlabelled = true;
        self
    }
}

/// A colour of the runner's palette, for plotters.
pub(super) const fn rgb(c: Colour) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The colours of the diagnostics (the runner's palette, after matplotlib's tab10).
pub(super) const RED: RGBColor = rgb(palette::RED);
pub(super) const BLUE: RGBColor = rgb(palette::BLUE);
pub(super) const GREEN: RGBColor = rgb(palette::GREEN);
pub(super) const BLACK: RGBColor = rgb(palette::BLACK);
pub(super) const PURPLE: RGBColor = rgb(palette::PURPLE);

/// Captions and layout of a panel.
pub(super) struct Panel<'a> {
    pub caption: &'a str,
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    /// Margins, as fractions of the data's span, around the data.
    pub x_margin: f64,
    pub y_margin: f64,
    pub x_ticks: usize,
    /// Values the y axis must show (0 for an error panel).
    pub y_include: &'a [f64],
}

impl<'a> Panel<'a> {
    pub fn new(caption: &'a str, x_desc: &'a str, y_desc: &'a str) -> Self {
        Self {
            caption,
            x_desc,
            y_desc,
            x_margin: 0.03,
            y_margin: 0.08,
            x_ticks: 6,
            y_include: &[],
        }
    }
}

pub(super) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A panel of `series` against one x axis, with an optional dashed line on a secondary (right)
/// y axis.
pub(super) fn xy_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    series: &[Series],
    secondary: Option<&Series>,
) -> anyhow::Result<()> {
    let all = series.iter().flat_map(|l| l.points.iter());
    let x = padded(bounds(all.clone().map(|p| p.0)), panel.x_margin);
    let y = padded(
        bounds(all.map(|p| p.1).chain(panel.y_include.iter().copied())),
        panel.y_margin,
    );
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(panel.caption, (FAMILY, 18))
        .margin(10)
        .margin_right(if secondary.is_some() { 10 } else { 25 })
        .x_label_area_size(40)
        .y_label_area_size(80)
        .right_y_label_area_size(if secondary.is_some() { 80 } else { 0 });
    let chart = builder
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(plotting)?;
    let mut occupied = Vec::new();
    for s in series {
        occupy(s, x, y, &mut occupied);
    }
    let mut labels: Vec<&str> = series
        .iter()
        .filter(|s| !s.unlabelled)
        .map(|s| s.label.as_str())
        .collect();
    let axes = ((panel.x_desc, panel.x_ticks), (panel.y_desc, 6));
    let Some(second) = secondary else {
        let mut chart = chart;
        mesh(&mut chart, axes.0, axes.1)?;
        for s in series {
            draw(&mut chart, s)?;
        }
        let position = legend_position(chart.plotting_area().dim_in_pixel(), &labels, &occupied);
        return legend(&mut chart, position);
    };
    // The secondary axis takes the right label area only once set, so it comes before the mesh.
    let s = padded(bounds(second.points.iter().map(|p| p.1)), 0.05);
    let mut chart = chart.set_secondary_coord(x.0..x.1, s.0..s.1);
    mesh(&mut chart, axes.0, axes.1)?;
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
    for line in series {
        draw(&mut chart, line)?;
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

/// Marks the area `s` covers, normalised, for the legend placement.
fn occupy(s: &Series, x: (f64, f64), y: (f64, f64), out: &mut Vec<(f64, f64)>) {
    match s.style {
        Style::Line | Style::LineDots(_) => trace(&s.points, x, y, out),
        Style::Dots(_) | Style::Squares(_) => {
            out.extend(s.points.iter().map(|&p| normalised(p, x, y)))
        }
    }
}

/// Axis labels, tick labels and grid of a panel; `(description, tick count)` per axis.
pub(super) fn mesh<'a, DB: DrawingBackend + 'a>(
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

fn draw<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, s: &Series) -> anyhow::Result<()> {
    let color = s.color;
    let points = s.points.iter().copied();
    let label = (!s.unlabelled).then_some(s.label.as_str());
    // The legend swatch is drawn at (x, y), the left middle of its 22-pixel slot.
    match s.style {
        Style::Line => {
            let a = chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(plotting)?;
            if let Some(label) = label {
                a.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                });
            }
        }
        Style::Dots(r) => {
            let dot = color.mix(0.6).filled();
            let a = chart
                .draw_series(points.map(|p| Circle::new(p, r, dot)))
                .map_err(plotting)?;
            if let Some(label) = label {
                a.label(label)
                    .legend(move |(x, y)| Circle::new((x + 11, y), r.max(3), dot));
            }
        }
        Style::Squares(r) => {
            let (r, stroke) = (r as i32, color.stroke_width(2));
            let a = chart
                .draw_series(
                    points
                        .map(|p| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], stroke)),
                )
                .map_err(plotting)?;
            if let Some(label) = label {
                a.label(label).legend(move |(x, y)| {
                    Rectangle::new([(x + 11 - r, y - r), (x + 11 + r, y + r)], stroke)
                });
            }
        }
        Style::LineDots(r) => {
            chart
                .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
                .map_err(plotting)?;
            let a = chart
                .draw_series(points.map(|p| Circle::new(p, r, color.filled())))
                .map_err(plotting)?;
            if let Some(label) = label {
                a.label(label).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (22, 0)], color.stroke_width(2))
                        + Circle::new((11, 0), r, color.filled())
                });
            }
        }
    }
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
pub(super) fn legend_position(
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

/// Tick labels for an axis from `lo` to `hi` with at most `ticks` ticks: fixed notation with
/// the decimals the tick spacing needs for moderate magnitudes, scientific otherwise.
pub(super) fn formatter(lo: f64, hi: f64, ticks: usize) -> impl Fn(&f64) -> String {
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
