//! The Kelvin–Helmholtz instability: ln M of the seeded mode (McNally et al. 2012's amplitude)
//! on every recorded frame, against the linear growth `σ t` anchored at the start of the linear
//! phase, where the fit begins.

use sph_engine::reference::KelvinHelmholtz;
use sph_engine::Frame;

use super::{short, Comparison, Layout, Panel, Series, BLUE, RED};

impl Comparison for KelvinHelmholtz {
    /// ln M of the frame.
    type Sample = f64;
    const LAYOUT: Layout = Layout {
        columns: 1,
        row_height: 480,
    };

    fn panel_sample(&self, frame: &Frame) -> f64 {
        self.mode_amplitude(frame).ln()
    }

    fn panels(&self, _last: &Frame, samples: &[(f64, f64)]) -> Vec<Panel> {
        let kh = self;
        let measured: Vec<(f64, f64)> = samples
            .iter()
            .copied()
            .filter(|(_, m)| m.is_finite())
            .collect();
        let [t0, t1] = kh.linear_phase;
        let sigma = kh.linear_growth_rate();
        let anchor = measured.iter().find(|(t, _)| *t >= t0 - 1e-12).copied();
        let linear = anchor
            .map(|(ta, ma)| vec![(ta, ma), (t1, ma + sigma * (t1 - ta))])
            .unwrap_or_default();
        let title = format!(
            "Seeded mode, Δv = {}, a = {}, linear σ = {:.3}",
            short(kh.layers.speed_difference),
            short(kh.layers.thickness),
            sigma
        );
        vec![Panel::new(title, "t", "ln M").with([
            Series::measured("SPH", BLUE, 3, measured),
            Series::line("linear growth σ t (fit window)", RED, linear),
        ])]
    }
}
