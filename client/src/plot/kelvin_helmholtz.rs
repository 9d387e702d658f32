//! The Kelvin–Helmholtz instability: ln M of the seeded mode (McNally et al. 2012's amplitude)
//! on every recorded frame, against the linear growth `σ t` anchored at the start of the linear
//! phase, where the fit begins.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::KelvinHelmholtz;
use sph_engine::Frame;

use super::chart::{xy_chart, Panel, Series, Style, BLUE, RED};
use super::{short, Comparison};

impl Comparison for KelvinHelmholtz {
    const HEIGHT: u32 = 480;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        _last: &Frame,
        frames: &[Frame],
    ) -> anyhow::Result<()> {
        let kh = self;
        let measured: Vec<(f64, f64)> = frames
            .iter()
            .map(|f| (f.t, kh.mode_amplitude(f).ln()))
            .filter(|(_, m)| m.is_finite())
            .collect();
        let [t0, t1] = kh.linear_phase;
        let sigma = kh.linear_growth_rate();
        let anchor = measured.iter().find(|(t, _)| *t >= t0 - 1e-12).copied();
        let linear = anchor
            .map(|(ta, ma)| vec![(ta, ma), (t1, ma + sigma * (t1 - ta))])
            .unwrap_or_default();
        let caption = format!(
            "Seeded mode, Δv = {}, a = {}, linear σ = {:.3}",
            short(kh.layers.speed_difference),
            short(kh.layers.thickness),
            sigma
        );
        xy_chart(
            area,
            &Panel::new(&caption, "t", "ln M"),
            &[
                Series::new("SPH", BLUE, Style::LineDots(3), measured),
                Series::new("linear growth σ t (fit window)", RED, Style::Line, linear),
            ],
            None,
        )
    }
}
