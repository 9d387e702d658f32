//! The hydrostatic tank: the final pressure against depth (particles, and their means in the
//! slabs `sph run` measures) against `ρ0 |g| (H − z)`; the slab means' error across the column;
//! and the two errors of `sph run` (profile and maximum speed) at every recorded frame.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::Frame;
use sph_runner::reference::HydrostaticSlabs;

use super::chart::{xy_chart, Panel, Series, Style, BLACK, BLUE, ORANGE, RED};
use super::{every_kth, short, Comparison, MAX_PROFILE_PARTICLES};

impl Comparison for HydrostaticSlabs {
    const HEIGHT: u32 = 480;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        last: &Frame,
        frames: &[Frame],
    ) -> anyhow::Result<()> {
        let (column, slabs) = (&self.column, self.slabs);
        let panels = area.split_evenly((1, 3));
        let height = column.surface - column.bottom;
        let scale = column.bottom_pressure();
        let depth = |z: f64| column.surface - z;
        let at = short(last.t);

        let (shown, particles) = every_kth(last.x.len(), MAX_PROFILE_PARTICLES);
        let dots = shown
            .iter()
            .map(|&i| (depth(last.x[i][column.axis]), last.p[i]))
            .collect();
        let bins = column.profile(last, slabs);
        let means = bins.iter().map(|b| (depth(b.z), b.p)).collect();
        let exact = vec![(0.0, 0.0), (height, column.pressure(column.bottom))];
        let caption = format!("Pressure against depth at t = {at}");
        xy_chart(
            &panels[0],
            &Panel::new(&caption, "depth H − z", "p"),
            &[
                Series::new(particles, BLUE, Style::Dots(2), dots),
                Series::new(
                    format!("slab means ({slabs} slabs)"),
                    ORANGE,
                    Style::Squares(4),
                    means,
                ),
                Series::new("ρ0 g (H − z)", RED, Style::Line, exact),
            ],
            None,
        )?;

        let errors = bins
            .iter()
            .map(|b| (depth(b.z), 100.0 * (b.p - b.exact) / scale))
            .collect();
        let caption = format!("Slab-mean pressure error at t = {at}");
        xy_chart(
            &panels[1],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(&caption, "depth H − z", "(p − ρ0 g (H − z)) / ρ0 g H (%)")
            },
            &[Series::new(
                "slab mean − exact",
                ORANGE,
                Style::LineDots(3),
                errors,
            )],
            None,
        )?;

        let history: Vec<_> = frames
            .iter()
            .map(|f| (f.t, column.errors(f, slabs)))
            .collect();
        xy_chart(
            &panels[2],
            &Panel {
                y_include: &[0.0],
                ..Panel::new("Errors against time", "t", "%")
            },
            &[
                Series::new(
                    "pressure profile, % of ρ0 g H",
                    ORANGE,
                    Style::LineDots(3),
                    history
                        .iter()
                        .map(|(t, e)| (*t, 100.0 * e.profile))
                        .collect(),
                ),
                Series::new(
                    "max speed, % of √(gH)",
                    BLACK,
                    Style::LineDots(3),
                    history
                        .iter()
                        .map(|(t, e)| (*t, 100.0 * e.max_speed))
                        .collect(),
                ),
            ],
            None,
        )
    }
}
