//! The collapse of a liquid column against a wall (dam break over a dry bed): the surge front
//! against the measurements of Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, 312, for a
//! column of width a and height 2a (docs/numerics.md, "Reference solutions").
//!
//! Martin & Moyce scale the front position Z (distance of the leading edge from the wall the
//! column stood against) by the column width, `Z/a`, and time by the free-fall scale,
//! `T = t·sqrt(2|g|/a)`.
//!
//! **The front of a frame** ([`DamBreak::front`]) is measured on the fluid particles near the
//! floor: those whose centre is less than [`FLOOR_BAND`] spacings above it. Sorted along the flow
//! axis from the wall, they form one connected sheet as long as consecutive particles are at most
//! [`MAX_GAP`] spacings apart; the front is the last particle of that sheet, plus half a spacing
//! (a particle's centre is half a spacing inside the edge of the liquid it stands for, so the
//! initial column measures exactly `Z = a`). Splash particles thrown ahead of the sheet, or
//! droplets that lost contact with it, are therefore ignored, and so is the spray high above
//! the floor.

use crate::scene::Frame;

/// Martin & Moyce (1952), column of height 2a: `(T, Z/a)`, `T = t·sqrt(2g/a)`.
pub const MARTIN_MOYCE_1952: [(f64, f64); 9] = [
    (0.832, 1.217),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
    (4.034, 4.944),
    (5.091, 6.980),
    (6.306, 8.966),
    (7.439, 10.963),
    (9.237, 13.970),
];

/// Height of the band above the floor, in lattice spacings, in which the front is sought.
pub const FLOOR_BAND: f64 = 3.0;

/// Largest gap along the flow, in lattice spacings, between consecutive particles of the band
/// that still belong to the same sheet of liquid (the support of a kernel with h = 1.3 Δx is
/// 2.6 Δx: particles 2 spacings apart still interact).
pub const MAX_GAP: f64 = 2.0;

/// Martin & Moyce's `Z/a` at `T`, linearly interpolated between the measurements; `None`
/// outside the measured range `[0.832, 9.237]`.
pub fn martin_moyce(t_star: f64) -> Option<f64> {
    let data = &MARTIN_MOYCE_1952;
    if !(data[0].0..=data[data.len() - 1].0).contains(&t_star) {
        return None;
    }
    data.windows(2).find(|w| t_star <= w[1].0).map(|w| {
        let ((t0, z0), (t1, z1)) = (w[0], w[1]);
        z0 + (z1 - z0) * (t_star - t0) / (t1 - t0)
    })
}

/// A dam-break set-up: the column and the tank corner it stands in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamBreak {
    /// Initial width a of the column, from the wall.
    pub column_width: f64,
    /// Initial height of the column (2a in Martin & Moyce's experiment).
    pub column_height: f64,
    /// |g|.
    pub g: f64,
    /// Position of the wall the column stands against, along `flow_axis`; the surge runs
    /// towards increasing coordinates.
    pub wall: f64,
    /// Position of the floor along `up_axis` (gravity along −`up_axis`).
    pub floor: f64,
    pub flow_axis: usize,
    pub up_axis: usize,
    /// Lattice spacing of the fluid.
    pub spacing: f64,
}

/// The front of one frame against the measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontSample {
    pub t: f64,
    /// `t·sqrt(2|g|/a)`.
    pub t_star: f64,
    /// Front position `Z/a` of the run.
    pub z_over_a: f64,
    /// Martin & Moyce's `Z/a` at `t_star`, if inside the measured range.
    pub reference: Option<f64>,
}

impl FrontSample {
    /// `(Z/a − Z_ref/a) / (Z_ref/a)`: positive when the run is ahead of the experiment.
    pub fn relative_error(&self) -> Option<f64> {
        self.reference.map(|r| (self.z_over_a - r) / r)
    }
}

impl DamBreak {
    /// `sqrt(2|g|/a)`, the inverse of Martin & Moyce's time unit.
    pub fn time_scale(&self) -> f64 {
        (2.0 * self.g / self.column_width).sqrt()
    }

    /// `T = t·sqrt(2|g|/a)`.
    pub fn nondimensional_time(&self, t: f64) -> f64 {
        t * self.time_scale()
    }

    /// The front position Z (distance from the wall) of `frame`, as defined in the module
    /// documentation; `None` when no fluid particle is near the floor.
    pub fn front(&self, frame: &Frame) -> Option<f64> {
        let band = FLOOR_BAND * self.spacing;
        let mut along: Vec<f64> = frame
            .x
            .iter()
            .filter(|x| x[self.up_axis] - self.floor < band)
            .map(|x| x[self.flow_axis] - self.wall)
            .collect();
        along.sort_by(f64::total_cmp);
        let first = *along.first()?;
        let gap = MAX_GAP * self.spacing;
        let mut last = first;
        for &z in &along[1..] {
            if z - last > gap {
                break;
            }
            last = z;
        }
        Some(last + 0.5 * self.spacing)
    }

    /// The front of `frame` in Martin & Moyce's units, with their measurement at that time.
    pub fn sample(&self, frame: &Frame) -> Option<FrontSample> {
        let z = self.front(frame)?;
        let t_star = self.nondimensional_time(frame.t);
        Some(FrontSample {
            t: frame.t,
            t_star,
            z_over_a: z / self.column_width,
            reference: martin_moyce(t_star),
        })
    }

    /// The front history of a run: the sample of every frame that has one, in frame order.
    pub fn front_history<'a>(
        &self,
        frames: impl IntoIterator<Item = &'a Frame<'a>>,
    ) -> Vec<FrontSample> {
        frames.into_iter().filter_map(|f| self.sample(f)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, x: &[[f64; 2]]) -> Frame<'static> {
        Frame {
            t,
            x: x.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            ..Default::default()
        }
    }

    fn set_up() -> DamBreak {
        DamBreak {
            column_width: 1.0,
            column_height: 2.0,
            g: 9.81,
            wall: 0.0,
            floor: 0.0,
            flow_axis: 0,
            up_axis: 1,
            spacing: 0.1,
        }
    }

    #[test]
    fn interpolates_the_measurements_and_refuses_to_extrapolate() {
        assert_eq!(martin_moyce(0.832), Some(1.217));
        assert_eq!(martin_moyce(9.237), Some(13.970));
        let mid = martin_moyce(0.5 * (1.997 + 2.547)).unwrap();
        assert!((mid - 0.5 * (2.292 + 2.995)).abs() < 1e-12);
        assert_eq!(martin_moyce(0.5), None);
        assert_eq!(martin_moyce(10.0), None);
    }

    #[test]
    fn nondimensional_time_uses_the_free_fall_scale() {
        let d = set_up();
        assert!((d.nondimensional_time(0.6) - 0.6 * (2.0f64 * 9.81).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_initial_column_measures_its_width() {
        let d = set_up();
        let mut x = Vec::new();
        for i in 0..10 {
            for j in 0..20 {
                x.push([(i as f64 + 0.5) * 0.1, (j as f64 + 0.5) * 0.1]);
            }
        }
        let z = d.front(&frame(0.0, &x)).unwrap();
        assert!((z - 1.0).abs() < 1e-12, "{z}");
    }

    #[test]
    fn splash_ahead_of_the_sheet_and_spray_above_it_are_ignored() {
        let d = set_up();
        let mut x: Vec<[f64; 2]> = (0..20).map(|i| [(i as f64 + 0.5) * 0.1, 0.05]).collect();
        x.push([2.1, 0.15]); // still attached: 0.15 behind the sheet's tip
        x.push([2.6, 0.05]); // a droplet 5 spacings ahead
        x.push([3.5, 0.9]); // spray high above the floor
        let z = d.front(&frame(0.1, &x)).unwrap();
        assert!((z - 2.15).abs() < 1e-12, "{z}");
        assert_eq!(d.front(&frame(0.1, &[[1.0, 0.5]])), None);
    }
}
