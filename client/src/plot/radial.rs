//! A point explosion or implosion (Sedov–Taylor, Noh): the final density against the distance
//! from the centre, particles as dots against the exact self-similar profile.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::{Noh, Sedov};
use sph_engine::Frame;
use sph_runner::reference::SedovShells;

use super::chart::{bounds, padded, xy_chart, Panel, Series, Style, BLUE, RED};
use super::{every_kth, short, Comparison, MAX_PROFILE_PARTICLES};

/// Samples of the exact profile out to the farthest particle.
const EXACT_SAMPLES: usize = 2000;

/// The panel's height, shared by both.
const HEIGHT: u32 = 520;

/// The exact density at a distance and time, and the centre.
trait RadialProfile {
    fn name(&self) -> &'static str;
    fn centre(&self) -> [f64; 3];
    fn density(&self, r: f64, t: f64) -> f64;
}

impl RadialProfile for Sedov {
    fn name(&self) -> &'static str {
        "exact (Sedov–Taylor)"
    }
    fn centre(&self) -> [f64; 3] {
        self.centre
    }
    fn density(&self, r: f64, t: f64) -> f64 {
        Sedov::density(self, r, t)
    }
}

impl RadialProfile for Noh {
    fn name(&self) -> &'static str {
        "exact (Noh)"
    }
    fn centre(&self) -> [f64; 3] {
        self.centre
    }
    fn density(&self, r: f64, t: f64) -> f64 {
        Noh::density(self, r, t)
    }
}

impl Comparison for SedovShells {
    const HEIGHT: u32 = HEIGHT;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        frame: &Frame,
        _frames: &[Frame],
    ) -> anyhow::Result<()> {
        draw(area, &self.blast, frame)
    }
}

impl Comparison for Noh {
    const HEIGHT: u32 = HEIGHT;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        frame: &Frame,
        _frames: &[Frame],
    ) -> anyhow::Result<()> {
        draw(area, self, frame)
    }
}

fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    exact: &dyn RadialProfile,
    frame: &Frame,
) -> anyhow::Result<()> {
    let c = exact.centre();
    let r: Vec<f64> = frame
        .x
        .iter()
        .map(|x| (0..3).map(|k| (x[k] - c[k]).powi(2)).sum::<f64>().sqrt())
        .collect();
    let (shown, particles_label) = every_kth(r.len(), MAX_PROFILE_PARTICLES);
    let (_, r1) = padded(bounds(r.iter().copied()), 0.0);
    let line = (0..EXACT_SAMPLES)
        .map(|k| {
            let rk = r1 * (k as f64 + 0.5) / EXACT_SAMPLES as f64;
            (rk, exact.density(rk, frame.t))
        })
        .collect();
    let dots = shown.iter().map(|&i| (r[i], frame.rho[i])).collect();
    let caption = format!("Density ρ against the distance r at t = {}", short(frame.t));
    let series = [
        Series::new(&particles_label, BLUE, Style::Dots(2), dots),
        Series::new(exact.name(), RED, Style::Line, line),
    ];
    let layout = Panel {
        x_margin: 0.0,
        x_ticks: 8,
        ..Panel::new(&caption, "r", "ρ")
    };
    xy_chart(area, &layout, &series, None)?;
    Ok(())
}
