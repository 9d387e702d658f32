//! A shock tube: the final density, velocity, pressure and internal energy along the tube,
//! particles as dots against the exact Riemann solution, in a 2×2 grid.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::ShockTube;
use sph_engine::Frame;

use super::chart::{bounds, padded, xy_chart, Panel, Series, Style, BLUE, RED};
use super::{every_kth, short, Comparison, MAX_PROFILE_PARTICLES};

/// Samples of the exact solution across the tube.
const EXACT_SAMPLES: usize = 2000;

impl Comparison for ShockTube {
    const HEIGHT: u32 = 760;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        frame: &Frame,
        _frames: &[Frame],
    ) -> anyhow::Result<()> {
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
        let panels = area.split_evenly((2, 2));
        for (panel, (name, symbol, particle, exact_at)) in panels.iter().zip(quantities.iter()) {
            let dots = shown
                .iter()
                .map(|&i| (frame.x[i][ax], particle(i)))
                .collect();
            let line = xs
                .iter()
                .enumerate()
                .map(|(k, &x)| (x, exact_at(k)))
                .collect();
            let caption = format!("{name} {symbol} along {axis} at t = {}", short(t));
            let series = [
                Series::new(&particles_label, BLUE, Style::Dots(2), dots),
                Series::new("exact (Riemann)", RED, Style::Line, line),
            ];
            let layout = Panel {
                x_margin: 0.0,
                x_ticks: 8,
                ..Panel::new(&caption, axis, symbol)
            };
            xy_chart(panel, &layout, &series, None)?;
        }
        Ok(())
    }
}
