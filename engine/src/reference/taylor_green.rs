//! The decaying Taylor–Green vortex in a periodic square box of side L (docs/numerics.md, "Reference
//! solutions"; Taylor & Green 1937), an exact solution of the incompressible Navier–Stokes
//! equations:
//!
//! `u = −U e^{bt} cos kx sin ky`, `v = U e^{bt} sin kx cos ky`,
//! `p = −ρ U² e^{2bt} (cos 2kx + cos 2ky) / 4`, `k = 2π/L`, `b = −2νk²`,
//!
//! so the largest speed is `U e^{bt}`; with L = 1 and ν = U L / Re, `b = −8π²/Re`.

use std::f64::consts::PI;

use crate::scene::Frame;

/// One Taylor–Green vortex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorGreen {
    /// Velocity amplitude U.
    pub u0: f64,
    /// Reynolds number U L / ν.
    pub reynolds: f64,
    /// Side L of the periodic box.
    pub period: f64,
    /// The box's lower corner (the field is `cos k(x − x0)` etc.).
    pub origin: [f64; 2],
}

/// Errors of a frame against the vortex, relative to the exact largest speed `U e^{bt}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorGreenErrors {
    /// `(max_a |v_a| − U e^{bt}) / (U e^{bt})`: positive when the run decays too slowly.
    pub max_speed: f64,
    /// `Σ_a |v_a − v(x_a, t)| / (N U e^{bt})`, the velocity field's mean error.
    pub l1_velocity: f64,
}

impl TaylorGreen {
    fn k(&self) -> f64 {
        2.0 * PI / self.period
    }

    /// The decay rate b = −2νk² (negative).
    pub fn decay_rate(&self) -> f64 {
        let nu = self.u0 * self.period / self.reynolds;
        -2.0 * nu * self.k() * self.k()
    }

    /// The exact largest speed at time `t`.
    pub fn max_speed(&self, t: f64) -> f64 {
        self.u0 * (self.decay_rate() * t).exp()
    }

    /// The exact velocity at `x` and time `t`.
    pub fn velocity(&self, x: [f64; 2], t: f64) -> [f64; 2] {
        let k = self.k();
        let (kx, ky) = (k * (x[0] - self.origin[0]), k * (x[1] - self.origin[1]));
        let amp = self.max_speed(t);
        [-amp * kx.cos() * ky.sin(), amp * kx.sin() * ky.cos()]
    }

    /// The exact pressure at `x` and time `t` for density `rho`, up to a constant.
    pub fn pressure(&self, rho: f64, x: [f64; 2], t: f64) -> f64 {
        let k = self.k();
        let (kx, ky) = (k * (x[0] - self.origin[0]), k * (x[1] - self.origin[1]));
        let amp = self.max_speed(t);
        -0.25 * rho * amp * amp * ((2.0 * kx).cos() + (2.0 * ky).cos())
    }

    /// The errors of `frame`.
    pub fn errors(&self, frame: &Frame) -> TaylorGreenErrors {
        let exact = self.max_speed(frame.t);
        let mut l1 = 0.0;
        for (x, v) in frame.x.iter().zip(frame.v.iter()) {
            let e = self.velocity([x[0], x[1]], frame.t);
            l1 += (v[0] - e[0]).hypot(v[1] - e[1]);
        }
        let n = frame.x.len().max(1) as f64;
        TaylorGreenErrors {
            max_speed: (largest_speed(frame) - exact) / exact,
            l1_velocity: l1 / (n * exact),
        }
    }
}

/// The largest particle speed of `frame`, in the x–y plane.
pub fn largest_speed(frame: &Frame) -> f64 {
    frame.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vortex() -> TaylorGreen {
        TaylorGreen {
            u0: 1.0,
            reynolds: 100.0,
            period: 1.0,
            origin: [0.0, 0.0],
        }
    }

    #[test]
    fn decay_rate_of_the_unit_box() {
        assert!((vortex().decay_rate() + 8.0 * PI * PI / 100.0).abs() < 1e-12);
    }

    /// The field is divergence-free and satisfies the momentum equation: check both by central
    /// differences at a few points (truncation error ~ δ² ≈ 1e-8).
    #[test]
    fn field_solves_navier_stokes() {
        let tg = vortex();
        let nu = 1.0 / 100.0;
        let d = 1e-4;
        for &(x, y, t) in &[(0.1, 0.7, 0.0), (0.33, 0.21, 0.5), (0.9, 0.45, 1.3)] {
            let u = |x: f64, y: f64, t: f64| tg.velocity([x, y], t);
            let p = |x: f64, y: f64| tg.pressure(1.0, [x, y], t);
            let div = (u(x + d, y, t)[0] - u(x - d, y, t)[0]) / (2.0 * d)
                + (u(x, y + d, t)[1] - u(x, y - d, t)[1]) / (2.0 * d);
            assert!(div.abs() < 1e-6, "div {div}");
            for c in 0..2 {
                let dudt = (u(x, y, t + d)[c] - u(x, y, t - d)[c]) / (2.0 * d);
                let v = u(x, y, t);
                let dx = (u(x + d, y, t)[c] - u(x - d, y, t)[c]) / (2.0 * d);
                let dy = (u(x, y + d, t)[c] - u(x, y - d, t)[c]) / (2.0 * d);
                let lap =
                    (u(x + d, y, t)[c] + u(x - d, y, t)[c] + u(x, y + d, t)[c] + u(x, y - d, t)[c]
                        - 4.0 * v[c])
                        / (d * d);
                let grad_p = if c == 0 {
                    (p(x + d, y) - p(x - d, y)) / (2.0 * d)
                } else {
                    (p(x, y + d) - p(x, y - d)) / (2.0 * d)
                };
                let residual = dudt + v[0] * dx + v[1] * dy + grad_p - nu * lap;
                assert!(residual.abs() < 1e-4, "momentum residual {residual}");
            }
        }
    }

    #[test]
    fn exact_frame_has_no_error() {
        let tg = vortex();
        let t = 0.7;
        let n = 20;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..n {
            for j in 0..n {
                let x = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
                let v = tg.velocity(x, t);
                frame.x.to_mut().push([x[0], x[1], 0.0]);
                frame.v.to_mut().push([v[0], v[1], 0.0]);
            }
        }
        let e = tg.errors(&frame);
        assert!(e.l1_velocity < 1e-14);
        // The lattice misses the exact extremum slightly: cos(π/20)² ≈ 0.9755.
        assert!(e.max_speed < 0.0 && e.max_speed > -0.03, "{}", e.max_speed);
    }
}
