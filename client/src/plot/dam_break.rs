//! The dam break: the surge front `Z/a` against `T = t·sqrt(2|g|/a)` from every recorded frame
//! against Martin & Moyce's (1952) measurements, and how far ahead of them it runs.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::dam_break::{DamBreak, MARTIN_MOYCE_1952};
use sph_engine::Frame;

use super::chart::{xy_chart, Panel, Series, Style, BLUE, RED};
use super::Comparison;

impl Comparison for DamBreak {
    const HEIGHT: u32 = 480;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        _last: &Frame,
        frames: &[Frame],
    ) -> anyhow::Result<()> {
        let dam = self;
        let panels = area.split_evenly((1, 2));
        let history = dam.front_history(frames);
        let t_last = history.iter().map(|s| s.t_star).fold(0.0, f64::max);
        // The measurements over the run's span, and at least the first one.
        let measured: Vec<(f64, f64)> = MARTIN_MOYCE_1952
            .iter()
            .enumerate()
            .filter(|&(k, &(t, _))| k == 0 || t <= t_last)
            .map(|(_, &p)| p)
            .collect();
        xy_chart(
            &panels[0],
            &Panel {
                y_include: &[0.0],
                ..Panel::new("Surge front", "T = t √(2g/a)", "Z / a")
            },
            &[
                Series::new(
                    "SPH",
                    BLUE,
                    Style::LineDots(3),
                    history.iter().map(|s| (s.t_star, s.z_over_a)).collect(),
                ),
                Series::new("Martin & Moyce 1952", RED, Style::Squares(5), measured),
            ],
            None,
        )?;
        let ahead = history
            .iter()
            .filter_map(|s| Some((s.t_star, 100.0 * s.relative_error()?)))
            .collect();
        xy_chart(
            &panels[1],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(
                    "Front ahead of Martin & Moyce (interpolated)",
                    "T = t √(2g/a)",
                    "(Z − Z_MM) / Z_MM (%)",
                )
            },
            &[Series::new("SPH", BLUE, Style::LineDots(3), ahead)],
            None,
        )
    }
}
