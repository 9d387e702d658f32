//! The data of the panels comparing a run with its reference: what `sph plot` draws below the
//! diagnostics and what `GET /v1/jobs/{id}/reference` answers (serialized as that JSON).

use serde::{Serialize, Serializer};

/// The comparison of one frame of a run with its reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferencePanels {
    /// The reference's name, as a case declares it.
    pub reference: &'static str,
    /// The frame compared.
    pub frame: FrameAt,
    /// The error norms of the run up to this frame, the primary one first; empty when the frame
    /// cannot be measured.
    pub norms: Vec<Norm>,
    /// How the panels are laid out in a figure.
    #[serde(flatten)]
    pub layout: Layout,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

impl ReferencePanels {
    /// The rows of panels in the layout's columns.
    pub fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.layout.columns.max(1))
    }
}

/// Which recorded frame: its index among the recording's fluid frames, and its time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrameAt {
    pub index: usize,
    pub t: f64,
}

/// One named error norm (`null` in JSON when it is not a number).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Norm {
    pub name: &'static str,
    pub value: f64,
}

/// The grid of a reference's panels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Layout {
    /// Panels per row.
    pub columns: usize,
    /// The height of a row in a figure 1500 pixels wide (the shape a panel reads best in).
    pub row_height: u32,
}

/// One pair of axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Values the y axis must show (0 for an error panel).
    pub y_include: Vec<f64>,
    /// The x axis spans the data exactly (a profile over the whole domain), with finer ticks.
    pub x_tight: bool,
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_include: Vec::new(),
            x_tight: false,
        }
    }

    /// The same panel with its y axis showing 0.
    pub fn with_zero(mut self) -> Self {
        self.y_include = vec![0.0];
        self
    }

    /// The same panel with its x axis spanning the data exactly.
    pub fn tight_x(mut self) -> Self {
        self.x_tight = true;
        self
    }

    /// The same panel with `series`.
    pub fn with(mut self, series: impl IntoIterator<Item = Series>) -> Self {
        self.series.extend(series);
        self
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Style {
    Line,
    /// Filled dots, translucent: many particles.
    Dots,
    /// Hollow squares: measurements and tabulated values.
    Squares,
}

/// A colour, `"#rrggbb"` in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Serialize for Colour {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2))
    }
}

/// Colours, after matplotlib's tab10.
pub const RED: Colour = Colour(214, 39, 40);
pub const BLUE: Colour = Colour(31, 119, 180);
pub const GREEN: Colour = Colour(44, 160, 44);
pub const BLACK: Colour = Colour(0, 0, 0);
pub const PURPLE: Colour = Colour(148, 103, 189);
pub const ORANGE: Colour = Colour(255, 127, 14);
pub const BROWN: Colour = Colour(140, 86, 75);
pub const GREY: Colour = Colour(127, 127, 127);
/// Distinct colours for series told apart by colour only (the times of a profile).
pub const PALETTE: [Colour; 7] = [BLUE, ORANGE, GREEN, RED, PURPLE, BROWN, GREY];

/// One series of a panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    pub name: String,
    pub style: Style,
    /// A line drawn through filled dots at its points (a measured series).
    pub markers: bool,
    /// Dot radius, or the squares' half-width, in pixels.
    pub size: u32,
    pub colour: Colour,
    /// Named in the legend (false for one of several series the legend names once).
    pub legend: bool,
    /// `[x, y]` pairs (`null` for a value that is not a number).
    pub points: Vec<(f64, f64)>,
}

impl Series {
    fn new(name: impl Into<String>, colour: Colour, style: Style, size: u32) -> Self {
        Self {
            name: name.into(),
            style,
            markers: false,
            size,
            colour,
            legend: true,
            points: Vec::new(),
        }
    }

    /// A line.
    pub fn line(name: impl Into<String>, colour: Colour, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, colour, Style::Line, 0).at(points)
    }

    /// Dots of radius `r`.
    pub fn dots(name: impl Into<String>, colour: Colour, r: u32, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, colour, Style::Dots, r).at(points)
    }

    /// Hollow squares of half-width `r`.
    pub fn squares(
        name: impl Into<String>,
        colour: Colour,
        r: u32,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self::new(name, colour, Style::Squares, r).at(points)
    }

    /// A line through dots of radius `r`.
    pub fn measured(
        name: impl Into<String>,
        colour: Colour,
        r: u32,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            markers: true,
            ..Self::new(name, colour, Style::Line, r).at(points)
        }
    }

    /// The same series without a legend entry.
    pub fn unlabelled(mut self) -> Self {
        self.legend = false;
        self
    }

    fn at(mut self, points: Vec<(f64, f64)>) -> Self {
        self.points = points;
        self
    }
}

/// The particles of a frame of `n` shown when at most `max` are: every k-th, and the legend
/// label that says so.
pub fn every_kth(n: usize, max: usize) -> (Vec<usize>, String) {
    let stride = n.div_ceil(max.max(1)).max(1);
    let label = if stride > 1 {
        format!("particles (1 in {stride})")
    } else {
        "particles".to_string()
    };
    ((0..n).step_by(stride).collect(), label)
}

/// A time for a title: at most four decimals, no trailing zeros.
pub fn short(t: f64) -> String {
    let s = format!("{t:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serializes_as_the_contract_says() {
        let panels = ReferencePanels {
            reference: "shock_tube",
            frame: FrameAt { index: 3, t: 0.5 },
            norms: vec![
                Norm {
                    name: "l1_density",
                    value: 0.25,
                },
                Norm {
                    name: "front_relative_error",
                    value: f64::NAN,
                },
            ],
            layout: Layout {
                columns: 2,
                row_height: 380,
            },
            panels: vec![Panel::new("Density", "x", "ρ").with_zero().with([
                Series::dots("particles", BLUE, 2, vec![(0.0, 1.0)]),
                Series::measured("SPH", RED, 3, vec![(1.0, 2.0)]).unlabelled(),
            ])],
        };
        let json = serde_json::to_value(&panels).unwrap();
        let expected = serde_json::json!({
            "reference": "shock_tube",
            "frame": {"index": 3, "t": 0.5},
            "norms": [{"name": "l1_density", "value": 0.25},
                      {"name": "front_relative_error", "value": null}],
            "columns": 2,
            "row_height": 380,
            "panels": [{
                "title": "Density", "x_label": "x", "y_label": "ρ",
                "y_include": [0.0], "x_tight": false,
                "series": [
                    {"name": "particles", "style": "dots", "markers": false, "size": 2,
                     "colour": "#1f77b4", "legend": true, "points": [[0.0, 1.0]]},
                    {"name": "SPH", "style": "line", "markers": true, "size": 3,
                     "colour": "#d62728", "legend": false, "points": [[1.0, 2.0]]}
                ]
            }]
        });
        assert_eq!(json, expected);
        assert_eq!(panels.rows(), 1);
    }

    #[test]
    fn every_kth_keeps_at_most_max_and_says_so() {
        assert_eq!(every_kth(5, 10), (vec![0, 1, 2, 3, 4], "particles".into()));
        let (shown, label) = every_kth(10, 4);
        assert_eq!(shown, [0, 3, 6, 9]);
        assert_eq!(label, "particles (1 in 3)");
    }

    #[test]
    fn short_times_drop_trailing_zeros() {
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(2.0), "2");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(0.123456), "0.1235");
    }
}
