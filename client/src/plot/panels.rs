//! The panels comparing a run with its reference, drawn from their data
//! ([`ReferencePanels`], computed by the runner as for the dashboard) in their grid.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_runner::reference::panels::{self as data, ReferencePanels};

use super::chart::{rgb, xy_chart, Panel, Series, Style};

/// Tick count of an x axis that spans its data exactly (a profile), and of any other.
const TIGHT_X_TICKS: usize = 8;

/// The figure's height for the panels of `figure`, in pixels.
pub(super) fn height(figure: &ReferencePanels) -> u32 {
    figure.rows() as u32 * figure.layout.row_height
}

/// Draws `figure`'s panels into `area`, row by row.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    figure: &ReferencePanels,
) -> anyhow::Result<()> {
    if figure.panels.is_empty() {
        return Ok(());
    }
    let cells = area.split_evenly((figure.rows(), figure.layout.columns.max(1)));
    for (cell, panel) in cells.iter().zip(&figure.panels) {
        let series: Vec<Series> = panel.series.iter().map(series).collect();
        let defaults = Panel::new(&panel.title, &panel.x_label, &panel.y_label);
        let layout = Panel {
            x_margin: if panel.x_tight {
                0.0
            } else {
                defaults.x_margin
            },
            x_ticks: if panel.x_tight {
                TIGHT_X_TICKS
            } else {
                defaults.x_ticks
            },
            y_include: &panel.y_include,
            ..defaults
        };
        xy_chart(cell, &layout, &series, None)?;
    }
    Ok(())
}

fn series(s: &data::Series) -> Series {
    let style = match (s.style, s.markers) {
        (data::Style::Line, false) => Style::Line,
        (data::Style::Line, true) => Style::LineDots(s.size),
        (data::Style::Dots, _) => Style::Dots(s.size),
        (data::Style::Squares, _) => Style::Squares(s.size),
    };
    let drawn = Series::new(s.name.clone(), rgb(s.colour), style, s.points.clone());
    if s.legend {
        drawn
    } else {
        drawn.unlabelled()
    }
}
