//! The decaying Taylor–Green vortex in the periodic unit box (NUMERICS.md, "Reference
//! solutions"): `u = −U e^{bt} cos 2πx sin 2πy`, `v = U e^{bt} sin 2πx cos 2πy`, with
//! `b = −8π²ν` and `ν = U·1/Re` for the box side 1. The largest speed over the box is
//! `U e^{bt}` (at x = 0, y = 1/4), so a run is measured by its maximum particle speed against
//! `U e^{−8π² U t/Re}` — `U e^{−8π² t/Re}` for the usual U = 1.

use std::f64::consts::PI;

use crate::scene::Frame;

/// A Taylor–Green vortex of amplitude `u0` at Reynolds number `reynolds` in the unit box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorGreen {
    pub u0: f64,
    pub reynolds: f64,
}

/// The maximum speed of one frame against the exact decay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecaySample {
    pub t: f64,
    /// Largest particle speed of the frame.
    pub max_speed: f64,
    /// `U e^{bt}`.
    pub exact: f64,
}

impl DecaySample {
    /// `max_speed / exact − 1`: negative when the run decays too fast.
    pub fn relative_error(&self) -> f64 {
        self.max_speed / self.exact - 1.0
    }
}

impl TaylorGreen {
    /// `−b = 8π² U / Re`, the decay rate of the velocity.
    pub fn decay_rate(&self) -> f64 {
        8.0 * PI * PI * self.u0 / self.reynolds
    }

    /// The exact maximum speed at `t`.
    pub fn max_speed(&self, t: f64) -> f64 {
        self.u0 * (-self.decay_rate() * t).exp()
    }

    /// The largest particle speed of `frame` against the exact one at `frame.t`.
    pub fn sample(&self, frame: &Frame) -> DecaySample {
        let max_speed = frame
            .v
            .iter()
            .map(|v| v.iter().map(|c| c * c).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        DecaySample {
            t: frame.t,
            max_speed,
            exact: self.max_speed(frame.t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exact_field_peaks_at_the_decayed_amplitude() {
        let tg = TaylorGreen {
            u0: 1.0,
            reynolds: 100.0,
        };
        let t = 0.7;
        // Sample the exact field on a fine lattice: its largest speed is U e^{bt}.
        let n = 200;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        let a = tg.max_speed(t);
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
                let u = -a * (2.0 * PI * x).cos() * (2.0 * PI * y).sin();
                let v = a * (2.0 * PI * x).sin() * (2.0 * PI * y).cos();
                frame.x.push([x, y, 0.0]);
                frame.v.push([u, v, 0.0]);
            }
        }
        let s = tg.sample(&frame);
        assert!(s.relative_error().abs() < 1e-12, "{s:?}");
        assert!((a - (-8.0 * PI * PI * t / 100.0).exp()).abs() < 1e-15);
        // A run that decays 10 % too fast shows it.
        frame.v.iter_mut().for_each(|v| v[0] *= 0.9);
        frame.v.iter_mut().for_each(|v| v[1] *= 0.9);
        assert!((tg.sample(&frame).relative_error() + 0.1).abs() < 1e-12);
    }
}
