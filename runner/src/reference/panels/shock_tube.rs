//! A shock tube: the density, velocity, pressure and internal energy along the tube, particles
//! as dots against the exact Riemann solution, in a 2×2 grid.

use sph_engine::reference::ShockTube;
use sph_engine::Frame;

use super::{
    bounds, every_kth, padded, short, Comparison, Layout, Panel, Series, BLUE,
    MAX_PROFILE_PARTICLES, RED,
};

/// Samples of the exact solution across the tube.
const EXACT_SAMPLES: usize = 2000;

impl Comparison for ShockTube {
    type Sample = ();
    const LAYOUT: Layout = Layout {
        columns: 2,
        row_height: 380,
    };

    fn panel_sample(&self, _frame: &Frame) {}

    fn panels(&self, frame: &Frame, _samples: &[(f64, ())]) -> Vec<Panel> {
        let tube = self;
        let (ax, t, gamma) = (tube.axis, frame.t, tube.exact.gamma());
        let (shown, particles_label) = every_kth(frame.x.len(), MAX_PROFILE_PARTICLES);
        let (x0, x1) = padded(bounds(frame.x.iter().map(|x| x[ax])), 0.0);
        let xs: Vec<f64> = (0..EXACT_SAMPLES)
            .map(|k| x0 + (x1 - x0) * k as f64 / (EXACT_SAMPLES - 1) as f64)
            .collect();
        let exact: Vec<_> = xs
            .iter()
            .map(|&x| tube.exact.at(x, t, tube.diaphragm))
            .collect();
        let axis = ["x", "y", "z"].get(ax).copied().unwrap_or("x");
        type Quantity<'q> = (
            &'q str,
            &'q str,
            Box<dyn Fn(usize) -> f64 + 'q>,
            Box<dyn Fn(usize) -> f64 + 'q>,
        );
        let quantities: [Quantity; 4] = [
            (
                "Density",
                "ρ",
                Box::new(|i| frame.rho[i]),
                Box::new(|k| exact[k].density),
            ),
            (
                "Velocity",
                "v",
                Box::new(|i| frame.v[i][ax]),
                Box::new(|k| exact[k].velocity),
            ),
            (
                "Pressure",
                "P",
                Box::new(|i| frame.p[i]),
                Box::new(|k| exact[k].pressure),
            ),
            (
                "Specific internal energy",
                "u",
                Box::new(|i| frame.u[i]),
                Box::new(|k| exact[k].internal_energy(gamma)),
            ),
        ];
        quantities
            .iter()
            .map(|(name, symbol, particle, exact_at)| {
                let points = shown
                    .iter()
                    .map(|&i| (frame.x[i][ax], particle(i)))
                    .collect();
                let line = xs
                    .iter()
                    .enumerate()
                    .map(|(k, &x)| (x, exact_at(k)))
                    .collect();
                let title = format!("{name} {symbol} along {axis} at t = {}", short(t));
                Panel::new(title, axis, symbol).tight_x().with([
                    Series::dots(&particles_label, BLUE, 2, points),
                    Series::line("exact (Riemann)", RED, line),
                ])
            })
            .collect()
    }
}
