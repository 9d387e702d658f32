//! The Taylor–Green vortex: the largest particle speed of every recorded frame against the
//! exact `U e^{bt}`, `b = −8π² U/(Re L)` (`−8π²/Re` in the unit box at U = 1), and its relative
//! error.

use sph_engine::reference::taylor_green::largest_speed;
use sph_engine::reference::TaylorGreen;
use sph_engine::Frame;

use super::{short, Comparison, Layout, Panel, Series, BLUE, RED};

/// Samples of the exact decay over the run.
const EXACT_SAMPLES: usize = 400;

/// The largest speed of a frame and its error against the exact decay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedSample {
    pub largest: f64,
    pub relative_error: f64,
}

impl Comparison for TaylorGreen {
    type Sample = SpeedSample;
    const LAYOUT: Layout = Layout {
        columns: 2,
        row_height: 480,
    };

    fn panel_sample(&self, frame: &Frame) -> SpeedSample {
        SpeedSample {
            largest: largest_speed(frame),
            relative_error: self.errors(frame).max_speed,
        }
    }

    fn panels(&self, _last: &Frame, samples: &[(f64, SpeedSample)]) -> Vec<Panel> {
        let tg = self;
        let end = samples.iter().map(|(t, _)| *t).fold(0.0, f64::max);
        let exact = (0..EXACT_SAMPLES)
            .map(|k| {
                let t = end * k as f64 / (EXACT_SAMPLES - 1) as f64;
                (t, tg.max_speed(t))
            })
            .collect();
        let title = format!("Maximum speed, Re = {}", short(tg.reynolds));
        let speed = Panel::new(title, "t", "max |v|").with([
            Series::measured(
                "SPH",
                BLUE,
                3,
                samples.iter().map(|(t, s)| (*t, s.largest)).collect(),
            ),
            Series::line("exact U e^(−8π² U t / (Re L))", RED, exact),
        ]);
        let error = Panel::new(
            "Maximum speed against the exact decay",
            "t",
            "(SPH − exact) / exact (%)",
        )
        .with_zero()
        .with([Series::measured(
            "SPH",
            BLUE,
            3,
            samples
                .iter()
                .map(|(t, s)| (*t, 100.0 * s.relative_error))
                .collect(),
        )]);
        vec![speed, error]
    }
}
