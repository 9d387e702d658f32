//! The lid-driven cavity against Ghia, Ghia & Shin (1982), "High-Re solutions for
//! incompressible flow using the Navier–Stokes equations and a multigrid method", J. Comput.
//! Phys. 48, 387–411, Table I: the u-velocity on the vertical centre line of a square cavity
//! whose top wall (the lid) slides along +x, at Re = U L/ν = 100 (docs/numerics.md, "Reference
//! solutions").
//!
//! **The centre line of a frame** ([`LidDrivenCavity::centre_line`]) is measured on the fluid
//! particles less than one lattice spacing from x = L/2 (the two columns either side of it on
//! the initial lattice), binned in rows one spacing high: each row's mean height and mean u,
//! both scaled (y/L from the bottom, u/U). The error at a tabulated point is the binned profile,
//! linearly interpolated to the point's height, minus Ghia's value; the points on the walls
//! (y = 0, y = L) are the boundary condition, not a measurement, and are left out.

use crate::scene::Frame;

/// Ghia et al. (1982), Table I, Re = 100: `(y/L, u/U)` on the vertical centre line x = L/2.
pub const GHIA_1982_RE100_U: [(f64, f64); 17] = [
    (1.0000, 1.00000),
    (0.9766, 0.84123),
    (0.9688, 0.78871),
    (0.9609, 0.73722),
    (0.9531, 0.68717),
    (0.8516, 0.23151),
    (0.7344, 0.00332),
    (0.6172, -0.13641),
    (0.5000, -0.20581),
    (0.4531, -0.21090),
    (0.2813, -0.15662),
    (0.1719, -0.10150),
    (0.1016, -0.06434),
    (0.0703, -0.04775),
    (0.0625, -0.04192),
    (0.0547, -0.03717),
    (0.0000, 0.00000),
];

/// Ghia et al.'s centre-line table at `reynolds`, if this module holds it (Re = 100 only).
pub fn ghia_1982_u(reynolds: f64) -> Option<&'static [(f64, f64)]> {
    ((reynolds - 100.0).abs() < 1e-9).then_some(&GHIA_1982_RE100_U[..])
}

/// A square cavity `[min[0], min[0] + side] × [min[1], min[1] + side]` in the x–y plane, the lid
/// at the top sliding along +x at `lid_velocity`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LidDrivenCavity {
    pub reynolds: f64,
    pub lid_velocity: f64,
    pub min: [f64; 2],
    pub side: f64,
    /// Lattice spacing of the fluid.
    pub spacing: f64,
}

/// One row of the centre-line profile, scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentreLineBin {
    /// Mean height of the row's particles above the floor, over the side: y/L.
    pub y: f64,
    /// Mean u of the row's particles over the lid velocity: u/U.
    pub u: f64,
    pub count: usize,
}

/// The profile at one of Ghia's points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentreLinePoint {
    pub y: f64,
    /// The run's u/U, interpolated in its binned profile.
    pub u: f64,
    /// Ghia's u/U.
    pub ghia: f64,
}

impl LidDrivenCavity {
    /// The binned centre-line profile of `frame`, from the floor up; empty rows are left out.
    pub fn centre_line(&self, frame: &Frame) -> Vec<CentreLineBin> {
        let centre = self.min[0] + 0.5 * self.side;
        let rows = (self.side / self.spacing).round().max(1.0) as usize;
        let mut y_sum = vec![0.0; rows];
        let mut u_sum = vec![0.0; rows];
        let mut count = vec![0usize; rows];
        for (x, v) in frame.x.iter().zip(frame.v.iter()) {
            if (x[0] - centre).abs() >= self.spacing {
                continue;
            }
            let y = (x[1] - self.min[1]) / self.side;
            if !(0.0..=1.0).contains(&y) {
                continue;
            }
            let k = ((y * rows as f64) as usize).min(rows - 1);
            y_sum[k] += y;
            u_sum[k] += v[0] / self.lid_velocity;
            count[k] += 1;
        }
        (0..rows)
            .filter(|&k| count[k] > 0)
            .map(|k| CentreLineBin {
                y: y_sum[k] / count[k] as f64,
                u: u_sum[k] / count[k] as f64,
                count: count[k],
            })
            .collect()
    }

    /// The run's profile at Ghia's interior points (inside the binned profile's range), from
    /// the top down as tabulated; empty when Ghia has no table at this Reynolds number.
    pub fn at_ghia_points(&self, frame: &Frame) -> Vec<CentreLinePoint> {
        let Some(table) = ghia_1982_u(self.reynolds) else {
            return Vec::new();
        };
        let bins = self.centre_line(frame);
        table
            .iter()
            .filter(|&&(y, _)| y > 0.0 && y < 1.0)
            .filter_map(|&(y, ghia)| {
                let w = bins.windows(2).find(|w| w[0].y <= y && y <= w[1].y)?;
                let f = (y - w[0].y) / (w[1].y - w[0].y);
                Some(CentreLinePoint {
                    y,
                    u: w[0].u + f * (w[1].u - w[0].u),
                    ghia,
                })
            })
            .collect()
    }

    /// Largest |u/U − Ghia| over [`LidDrivenCavity::at_ghia_points`]; `None` without points.
    pub fn max_error(&self, frame: &Frame) -> Option<f64> {
        let points = self.at_ghia_points(frame);
        (!points.is_empty()).then(|| {
            points
                .iter()
                .map(|p| (p.u - p.ghia).abs())
                .fold(0.0, f64::max)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cavity() -> LidDrivenCavity {
        LidDrivenCavity {
            reynolds: 100.0,
            lid_velocity: 2.0,
            min: [1.0, -1.0],
            side: 1.0,
            spacing: 0.02,
        }
    }

    /// A lattice frame whose u is `u(y/L)·U` everywhere.
    fn frame(c: &LidDrivenCavity, u: impl Fn(f64) -> f64) -> Frame<'static> {
        let n = (c.side / c.spacing).round() as usize;
        let mut f = Frame::default();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = ((i as f64 + 0.5) * c.spacing, (j as f64 + 0.5) * c.spacing);
                f.x.to_mut().push([c.min[0] + x, c.min[1] + y, 0.0]);
                f.v.to_mut()
                    .push([u(y / c.side) * c.lid_velocity, 0.3, 0.0]);
            }
        }
        f
    }

    /// Ghia's table, linearly interpolated.
    fn ghia(y: f64) -> f64 {
        let t = &GHIA_1982_RE100_U;
        let w = t.windows(2).find(|w| w[1].0 <= y && y <= w[0].0).unwrap();
        w[1].1 + (y - w[1].0) / (w[0].0 - w[1].0) * (w[0].1 - w[1].1)
    }

    #[test]
    fn a_profile_through_ghias_points_has_no_error_and_a_shift_shows() {
        let c = cavity();
        let f = frame(&c, ghia);
        let bins = c.centre_line(&f);
        assert_eq!(bins.len(), 50);
        // Two columns, at x = L/2 ± Δx/2, in every row.
        assert!(bins.iter().all(|b| b.count == 2), "{bins:?}");
        let points = c.at_ghia_points(&f);
        // The interior points inside [Δx/2, 1 − Δx/2]: all 15.
        assert_eq!(points.len(), 15);
        // Interpolating an interpolant on a 0.02 lattice: the kinks of the table cost < 0.01.
        let e = c.max_error(&f).unwrap();
        assert!(e < 0.01, "{e}");
        let shifted = frame(&c, |y| ghia(y) + 0.05);
        let e = c.max_error(&shifted).unwrap();
        assert!((e - 0.05).abs() < 0.01, "{e}");
    }

    #[test]
    fn only_re_100_is_tabulated() {
        assert!(ghia_1982_u(100.0).is_some());
        let c = LidDrivenCavity {
            reynolds: 400.0,
            ..cavity()
        };
        assert!(c.at_ghia_points(&frame(&c, |y| y)).is_empty());
        assert_eq!(c.max_error(&frame(&c, |y| y)), None);
    }
}
