//! The dam break: the surge front `Z/a` against `T = t·sqrt(2|g|/a)` from every recorded frame
//! against Martin & Moyce's (1952) measurements, and how far ahead of them it runs.

use sph_engine::reference::dam_break::{DamBreak, FrontSample, MARTIN_MOYCE_1952};
use sph_engine::Frame;

use super::{Comparison, Layout, Panel, Series, BLUE, RED};

impl Comparison for DamBreak {
    /// The front, when there is fluid on the floor.
    type Sample = Option<FrontSample>;
    const LAYOUT: Layout = Layout {
        columns: 2,
        row_height: 480,
    };

    fn panel_sample(&self, frame: &Frame) -> Option<FrontSample> {
        self.sample(frame)
    }

    fn panels(&self, _last: &Frame, samples: &[(f64, Option<FrontSample>)]) -> Vec<Panel> {
        let history: Vec<&FrontSample> = samples.iter().filter_map(|(_, s)| s.as_ref()).collect();
        let t_last = history.iter().map(|s| s.t_star).fold(0.0, f64::max);
        // The measurements over the run's span, and at least the first one.
        let measured: Vec<(f64, f64)> = MARTIN_MOYCE_1952
            .iter()
            .enumerate()
            .filter(|&(k, &(t, _))| k == 0 || t <= t_last)
            .map(|(_, &p)| p)
            .collect();
        let front = Panel::new("Surge front", "T = t √(2g/a)", "Z / a")
            .with_zero()
            .with([
                Series::measured(
                    "SPH",
                    BLUE,
                    3,
                    history.iter().map(|s| (s.t_star, s.z_over_a)).collect(),
                ),
                Series::squares("Martin & Moyce 1952", RED, 5, measured),
            ]);
        let ahead = history
            .iter()
            .filter_map(|s| Some((s.t_star, 100.0 * s.relative_error()?)))
            .collect();
        let ahead = Panel::new(
            "Front ahead of Martin & Moyce (interpolated)",
            "T = t √(2g/a)",
            "(Z − Z_MM) / Z_MM (%)",
        )
        .with_zero()
        .with([Series::measured("SPH", BLUE, 3, ahead)]);
        vec![front, ahead]
    }
}
