//! The hydrostatic tank: the pressure against depth (particles, and their means in the slabs
//! `sph run` measures) against `ρ0 |g| (H − z)`; the slab means' error across the column; and
//! the two errors of `sph run` (profile and maximum speed) at every recorded frame.

use sph_engine::reference::HydrostaticErrors;
use sph_engine::Frame;

use super::{
    every_kth, short, Comparison, Layout, Panel, Series, BLACK, BLUE, MAX_PROFILE_PARTICLES,
    ORANGE, RED,
};
use crate::reference::HydrostaticSlabs;

impl Comparison for HydrostaticSlabs {
    /// The frame's errors, for the panel of errors against time.
    type Sample = HydrostaticErrors;
    const LAYOUT: Layout = Layout {
        columns: 3,
        row_height: 480,
    };

    fn panel_sample(&self, frame: &Frame) -> HydrostaticErrors {
        self.column.errors(frame, self.slabs)
    }

    fn panels(&self, last: &Frame, samples: &[(f64, HydrostaticErrors)]) -> Vec<Panel> {
        let (column, slabs) = (&self.column, self.slabs);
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
        let profile = Panel::new(
            format!("Pressure against depth at t = {at}"),
            "depth H − z",
            "p",
        )
        .with([
            Series::dots(particles, BLUE, 2, dots),
            Series::squares(format!("slab means ({slabs} slabs)"), ORANGE, 4, means),
            Series::line("ρ0 g (H − z)", RED, exact),
        ]);

        let errors = bins
            .iter()
            .map(|b| (depth(b.z), 100.0 * (b.p - b.exact) / scale))
            .collect();
        let slab_errors = Panel::new(
            format!("Slab-mean pressure error at t = {at}"),
            "depth H − z",
            "(p − ρ0 g (H − z)) / ρ0 g H (%)",
        )
        .with_zero()
        .with([Series::measured("slab mean − exact", ORANGE, 3, errors)]);

        let in_time = Panel::new("Errors against time", "t", "%")
            .with_zero()
            .with([
                Series::measured(
                    "pressure profile, % of ρ0 g H",
                    ORANGE,
                    3,
                    samples
                        .iter()
                        .map(|(t, e)| (*t, 100.0 * e.profile))
                        .collect(),
                ),
                Series::measured(
                    "max speed, % of √(gH)",
                    BLACK,
                    3,
                    samples
                        .iter()
                        .map(|(t, e)| (*t, 100.0 * e.max_speed))
                        .collect(),
                ),
            ]);
        vec![profile, slab_errors, in_time]
    }
}
