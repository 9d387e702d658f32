//! The Taylor–Green vortex: the largest particle speed of every recorded frame against the
//! exact `U e^{bt}`, `b = −8π² U/(Re L)` (`−8π²/Re` in the unit box at U = 1), and its relative
//! error.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::taylor_green::largest_speed;
use sph_engine::reference::TaylorGreen;
use sph_engine::Frame;

use super::chart::{xy_chart, Panel, Series, Style, BLUE, RED};
use super::{short, Comparison};

/// Samples of the exact decay over the run.
const EXACT_SAMPLES: usize = 400;

impl Comparison for TaylorGreen {
    const HEIGHT: u32 = 480;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        _last: &Frame,
        frames: &[Frame],
    ) -> anyhow::Result<()> {
        let tg = self;
        let panels = area.split_evenly((1, 2));
        let end = frames.iter().map(|f| f.t).fold(0.0, f64::max);
        let exact = (0..EXACT_SAMPLES)
            .map(|k| {
                let t = end * k as f64 / (EXACT_SAMPLES - 1) as f64;
                (t, tg.max_speed(t))
            })
            .collect();
        let caption = format!("Maximum speed, Re = {}", short(tg.reynolds));
        xy_chart(
            &panels[0],
            &Panel::new(&caption, "t", "max |v|"),
            &[
                Series::new(
                    "SPH",
                    BLUE,
                    Style::LineDots(3),
                    frames.iter().map(|f| (f.t, largest_speed(f))).collect(),
                ),
                Series::new("exact U e^(−8π² U t / (Re L))", RED, Style::Line, exact),
            ],
            None,
        )?;
        xy_chart(
            &panels[1],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(
                    "Maximum speed against the exact decay",
                    "t",
                    "(SPH − exact) / exact (%)",
                )
            },
            &[Series::new(
                "SPH",
                BLUE,
                Style::LineDots(3),
                frames
                    .iter()
                    .map(|f| (f.t, 100.0 * tg.errors(f).max_speed))
                    .collect(),
            )],
            None,
        )
    }
}
