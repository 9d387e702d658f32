//! A point explosion or implosion (Sedov–Taylor, Noh): the density against the distance from
//! the centre, particles as dots against the exact self-similar profile.

use sph_engine::reference::{Noh, Sedov};
use sph_engine::Frame;

use super::{
    bounds, every_kth, padded, short, Comparison, Layout, Panel, Series, BLUE,
    MAX_PROFILE_PARTICLES, RED,
};
use crate::reference::SedovShells;

/// Samples of the exact profile out to the farthest particle.
const EXACT_SAMPLES: usize = 2000;

/// The layout, shared by both.
const LAYOUT: Layout = Layout {
    columns: 1,
    row_height: 520,
};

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
    type Sample = ();
    const LAYOUT: Layout = LAYOUT;

    fn panel_sample(&self, _frame: &Frame) {}

    fn panels(&self, frame: &Frame, _samples: &[(f64, ())]) -> Vec<Panel> {
        vec![density(&self.blast, frame)]
    }
}

impl Comparison for Noh {
    type Sample = ();
    const LAYOUT: Layout = LAYOUT;

    fn panel_sample(&self, _frame: &Frame) {}

    fn panels(&self, frame: &Frame, _samples: &[(f64, ())]) -> Vec<Panel> {
        vec![density(self, frame)]
    }
}

fn density(exact: &dyn RadialProfile, frame: &Frame) -> Panel {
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
    let title = format!("Density ρ against the distance r at t = {}", short(frame.t));
    Panel::new(title, "r", "ρ").tight_x().with([
        Series::dots(particles_label, BLUE, 2, dots),
        Series::line(exact.name(), RED, line),
    ])
}
