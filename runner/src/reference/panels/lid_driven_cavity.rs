//! The lid-driven cavity: u on the vertical centre line of the frame (rows one spacing high)
//! against Ghia et al. (1982), and the difference at their tabulated points.

use sph_engine::reference::ghia::{ghia_1982_u, LidDrivenCavity};
use sph_engine::Frame;

use super::{short, Comparison, Layout, Panel, Series, BLUE, RED};

impl Comparison for LidDrivenCavity {
    type Sample = ();
    const LAYOUT: Layout = Layout {
        columns: 2,
        row_height: 560,
    };

    fn panel_sample(&self, _frame: &Frame) {}

    fn panels(&self, frame: &Frame, _samples: &[(f64, ())]) -> Vec<Panel> {
        let cavity = self;
        let re = short(cavity.reynolds);
        let mut profile = vec![Series::measured(
            "SPH (rows of one spacing)",
            BLUE,
            2,
            cavity
                .centre_line(frame)
                .iter()
                .map(|b| (b.u, b.y))
                .collect(),
        )];
        if let Some(table) = ghia_1982_u(cavity.reynolds) {
            profile.push(Series::squares(
                format!("Ghia et al. 1982, Re = {re}"),
                RED,
                5,
                table.iter().map(|&(y, u)| (u, y)).collect(),
            ));
        }
        let title = format!("u on the vertical centre line at t = {}", short(frame.t));
        let centre_line = Panel::new(title, "u / U", "y / L").with(profile);
        let points = cavity.at_ghia_points(frame);
        let title = if ghia_1982_u(cavity.reynolds).is_some() {
            let max = points
                .iter()
                .map(|p| (p.u - p.ghia).abs())
                .fold(0.0, f64::max);
            format!("SPH − Ghia at the tabulated points (max {max:.3})")
        } else {
            format!("No Ghia et al. table at Re = {re}")
        };
        let difference = Panel::new(title, "y / L", "(u − u_Ghia) / U")
            .with_zero()
            .with([Series::measured(
                "SPH − Ghia",
                BLUE,
                3,
                points.iter().map(|p| (p.y, p.u - p.ghia)).collect(),
            )]);
        vec![centre_line, difference]
    }
}
