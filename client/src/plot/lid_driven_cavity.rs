//! The lid-driven cavity: u on the vertical centre line of the final frame (rows one spacing
//! high) against Ghia et al. (1982), and the difference at their tabulated points.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::ghia::{ghia_1982_u, LidDrivenCavity};
use sph_engine::Frame;

use super::chart::{xy_chart, Panel, Series, Style, BLUE, RED};
use super::{short, Comparison};

impl Comparison for LidDrivenCavity {
    const HEIGHT: u32 = 560;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        frame: &Frame,
        _frames: &[Frame],
    ) -> anyhow::Result<()> {
        let cavity = self;
        let panels = area.split_evenly((1, 2));
        let re = short(cavity.reynolds);
        let mut profile = vec![Series::new(
            "SPH (rows of one spacing)",
            BLUE,
            Style::LineDots(2),
            cavity
                .centre_line(frame)
                .iter()
                .map(|b| (b.u, b.y))
                .collect(),
        )];
        if let Some(table) = ghia_1982_u(cavity.reynolds) {
            profile.push(Series::new(
                format!("Ghia et al. 1982, Re = {re}"),
                RED,
                Style::Squares(5),
                table.iter().map(|&(y, u)| (u, y)).collect(),
            ));
        }
        let caption = format!("u on the vertical centre line at t = {}", short(frame.t));
        xy_chart(
            &panels[0],
            &Panel::new(&caption, "u / U", "y / L"),
            &profile,
            None,
        )?;
        let points = cavity.at_ghia_points(frame);
        let caption = if ghia_1982_u(cavity.reynolds).is_some() {
            let max = points
                .iter()
                .map(|p| (p.u - p.ghia).abs())
                .fold(0.0, f64::max);
            format!("SPH − Ghia at the tabulated points (max {max:.3})")
        } else {
            format!("No Ghia et al. table at Re = {re}")
        };
        xy_chart(
            &panels[1],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(&caption, "y / L", "(u − u_Ghia) / U")
            },
            &[Series::new(
                "SPH − Ghia",
                BLUE,
                Style::LineDots(3),
                points.iter().map(|p| (p.y, p.u - p.ghia)).collect(),
            )],
            None,
        )
    }
}
