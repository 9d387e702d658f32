//! Plane channel flows started from rest, with their series solutions (Morris, Fox & Zhu 1997,
//! JCP 136:214, eq. 21–22; docs/numerics.md "Reference solutions"), y the distance from the plate at
//! rest, L the distance between the plates:
//!
//! - **Poiseuille**, plates at rest, body force F along the flow:
//!   `v(y,t) = F/(2ν) y(L−y) − Σ_{n≥0} 4FL²/(νπ³(2n+1)³) sin((2n+1)πy/L) e^{−(2n+1)²π²νt/L²}`;
//! - **Couette**, the plate at y = L sliding at V0:
//!   `v(y,t) = V0 y/L + Σ_{n≥1} 2V0(−1)ⁿ/(nπ) sin(nπy/L) e^{−n²π²νt/L²}`.
//!
//! At t = 0 both series are the sine series of minus the steady profile, so v = 0 inside the
//! channel; for t > 0 they converge exponentially and are summed until the tail is below
//! [`TOLERANCE`] of the peak speed. At early times (`π²νt/L² < 1`) they converge slowly (the
//! number of terms grows as `(νt/L²)^{−1/2}` and beyond: ν = 1e-35 hung a run), so there the
//! same solution is summed by images of the plates instead (Carslaw & Jaeger 1959, §2.5 and
//! §3.3), whose terms fall as `e^{−n²L²/(4νt)}`: with `η(x) = x/(2√(νt))`,
//!
//! - Poiseuille: `v = F t − Σ_{n≥0} (−1)ⁿ [G(nL + y) + G((n+1)L − y)]`,
//!   `G(x) = F t · 4 i²erfc η(x) = F t [(1 + 2η²) erfc η − (2/√π) η e^{−η²}]`
//!   (the response of a half-space to a wall value rising as F t);
//! - Couette: `v = V0 Σ_{n≥0} [erfc η((2n+1)L − y) − erfc η((2n+1)L + y)]`.
//!
//! The error of a run is measured on the velocity profile: the fluid particles binned in slabs across the channel, each slab's mean of
//! `v_flow − v_exact(y, t)` over its particles (so the slab averages along the flow), and the
//! largest |mean| over the slabs, divided by the steady peak speed (F L²/(8ν), or V0).

use std::f64::consts::PI;

use crate::scene::Frame;

/// Relative accuracy (of the peak speed) to which the series are summed for t > 0.
pub const TOLERANCE: f64 = 1e-13;
/// Most terms of the sine series summed (it is used only where `π²νt/L² ≥ IMAGES_BELOW`, where
/// a few dozen suffice).
const MAX_TERMS: usize = 1 << 12;
/// Below this `c = π²νt/L²` the solution is summed by images, above it by the sine series:
/// at c = 1 the images' n-th term is ≈ erfc(1.57 n) and the series' ratio e^{−3}, so either
/// converges within a few dozen terms.
const IMAGES_BELOW: f64 = 1.0;
/// Most image pairs summed (at c < 1 the tenth is below 1e-80 of the first).
const MAX_IMAGES: usize = 64;

/// Which flow, and what drives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChannelDrive {
    /// Both plates at rest, a body force per unit mass F (m/s²) along the flow.
    Poiseuille { body_force: f64 },
    /// The plate at y = L slides along the flow at V0 (m/s), the one at y = 0 is at rest.
    Couette { wall_velocity: f64 },
}

/// A plane channel between plates normal to `axis`, at `lower_plate` and `lower_plate + width`
/// along it; the flow is along `flow_axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelFlow {
    pub drive: ChannelDrive,
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
    /// Distance L between the plates.
    pub width: f64,
    /// Position of the plate at rest (the lower plate) along `axis`.
    pub lower_plate: f64,
    /// The axis across the channel (normal to the plates).
    pub axis: usize,
    /// The axis along the flow.
    pub flow_axis: usize,
}

/// One slab of the measured profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileBin {
    /// Mean distance from the lower plate of the slab's particles.
    pub y: f64,
    /// Mean flow velocity of the slab's particles.
    pub v: f64,
    /// Mean of the exact velocity at the particles' positions.
    pub exact: f64,
    pub count: usize,
}

/// A frame's profile against the series.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelProfileErrors {
    pub t: f64,
    /// The slabs from the lower plate up; empty slabs are left out.
    pub bins: Vec<ProfileBin>,
    /// Largest |mean(v − v_exact)| over the slabs, divided by the steady peak speed.
    pub max: f64,
    /// Root mean square over the slabs of the same, divided by the steady peak speed.
    pub rms: f64,
    /// The exact centre-line speed at t, divided by the steady peak speed.
    pub centre: f64,
    /// Fluid particles outside the plates (which never happens with a sound wall).
    pub outside: usize,
}

impl ChannelFlow {
    /// The steady peak speed: `F L²/(8ν)` at the centre line, or `V0` at the moving plate.
    pub fn peak_speed(&self) -> f64 {
        match self.drive {
            ChannelDrive::Poiseuille { body_force } => {
                body_force * self.width * self.width / (8.0 * self.nu)
            }
            ChannelDrive::Couette { wall_velocity } => wall_velocity,
        }
    }

    /// The viscous diffusion time `L²/ν`; the slowest mode decays as `e^{−π² t ν/L²}`.
    pub fn diffusion_time(&self) -> f64 {
        self.width * self.width / self.nu
    }

    /// The steady profile at distance `y` from the lower plate.
    pub fn steady(&self, y: f64) -> f64 {
        let l = self.width;
        match self.drive {
            ChannelDrive::Poiseuille { body_force } => body_force / (2.0 * self.nu) * y * (l - y),
            ChannelDrive::Couette { wall_velocity } => wall_velocity * y / l,
        }
    }

    /// The k-th mode of the transient (k ≥ 1; Poiseuille has odd wavenumbers only): its
    /// wavenumber index j in `sin(jπy/L) e^{−j²π²νt/L²}` and its amplitude.
    fn mode(&self, k: usize) -> (f64, f64) {
        match self.drive {
            ChannelDrive::Poiseuille { body_force } => {
                let j = (2 * k - 1) as f64;
                let amp = -4.0 * body_force * self.width * self.width
                    / (self.nu * PI.powi(3))
                    / (j * j * j);
                (j, amp)
            }
            ChannelDrive::Couette { wall_velocity } => {
                let j = k as f64;
                let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
                (j, sign * 2.0 * wall_velocity / (j * PI))
            }
        }
    }

    /// The series with its first `terms` modes, at distance `y` from the lower plate and time
    /// `t` (for convergence studies; [`ChannelFlow::velocity`] picks the number of terms).
    pub fn velocity_terms(&self, y: f64, t: f64, terms: usize) -> f64 {
        let s = PI * y / self.width;
        let c = PI * PI * t / self.diffusion_time();
        let mut v = self.steady(y);
        for k in 1..=terms {
            let (j, amp) = self.mode(k);
            v += amp * (j * s).sin() * (-j * j * c).exp();
        }
        v
    }

    /// The exact velocity along the flow at distance `y` from the lower plate (0 ≤ y ≤ L) and
    /// time `t`. At t ≤ 0 the fluid is at rest (the moving Couette plate excepted, v(L) = V0);
    /// for t > 0 the series (or, early on, the images) are summed until their tail is below
    /// [`TOLERANCE`] of the peak speed.
    pub fn velocity(&self, y: f64, t: f64) -> f64 {
        let l = self.width;
        if t <= 0.0 {
            return match self.drive {
                ChannelDrive::Couette { wall_velocity } if y >= l => wall_velocity,
                _ => 0.0,
            };
        }
        let s = PI * y / l;
        let c = PI * PI * t / self.diffusion_time();
        if c < IMAGES_BELOW {
            return self.velocity_images(y, t);
        }
        let tol = TOLERANCE * self.peak_speed().abs();
        let mut v = self.steady(y);
        for k in 1..=MAX_TERMS {
            let (j, amp) = self.mode(k);
            let decay = (-j * j * c).exp();
            v += amp * (j * s).sin() * decay;
            // The moduli of the remaining terms fall at least geometrically with the ratio
            // q = e^{−(2j+1)c} of the next to this one (amplitudes do not grow).
            let q = (-(2.0 * j + 1.0) * c).exp();
            if q < 1.0 && amp.abs() * decay * q / (1.0 - q) < tol {
                break;
            }
        }
        v
    }

    /// The solution summed by images of the plates (t > 0), fast where `νt/L²` is small; see
    /// the module's documentation.
    pub fn velocity_images(&self, y: f64, t: f64) -> f64 {
        let l = self.width;
        let scale = 1.0 / (2.0 * (self.nu * t).sqrt());
        let tol = TOLERANCE * self.peak_speed().abs();
        match self.drive {
            ChannelDrive::Poiseuille { body_force } => {
                let ramp = body_force * t;
                // F t · 4 i²erfc η: the half-space's response at distance x.
                let g = |x: f64| {
                    let eta = x * scale;
                    let e = (1.0 + 2.0 * eta * eta) * libm::erfc(eta)
                        - 2.0 / PI.sqrt() * eta * (-eta * eta).exp();
                    ramp * e
                };
                let mut v = ramp;
                for n in 0..MAX_IMAGES {
                    let term = g(n as f64 * l + y) + g((n + 1) as f64 * l - y);
                    v -= if n % 2 == 0 { term } else { -term };
                    if n > 0 && term.abs() < tol {
                        break;
                    }
                }
                v
            }
            ChannelDrive::Couette { wall_velocity } => {
                let mut v = 0.0;
                for n in 0..MAX_IMAGES {
                    let odd = (2 * n + 1) as f64 * l;
                    let term = libm::erfc((odd - y) * scale) - libm::erfc((odd + y) * scale);
                    v += wall_velocity * term;
                    if (wall_velocity * term).abs() < tol {
                        break;
                    }
                }
                v
            }
        }
    }

    /// The exact profile at time `t`, `(y, v)` at `samples` (≥ 2) evenly spaced distances from
    /// the lower plate to the upper one.
    pub fn exact_profile(&self, t: f64, samples: usize) -> Vec<(f64, f64)> {
        let n = samples.max(2);
        (0..n)
            .map(|k| {
                let y = self.width * k as f64 / (n - 1) as f64;
                (y, self.velocity(y, t))
            })
            .collect()
    }

    /// Distance from the lower plate of a position.
    pub fn distance(&self, x: &[f64; 3]) -> f64 {
        x[self.axis] - self.lower_plate
    }

    /// The profile of `frame` against the series at `frame.t`, in `slabs` equal slabs across
    /// the channel.
    pub fn errors(&self, frame: &Frame, slabs: usize) -> ChannelProfileErrors {
        let l = self.width;
        let mut y_sum = vec![0.0; slabs];
        let mut v_sum = vec![0.0; slabs];
        let mut exact_sum = vec![0.0; slabs];
        let mut count = vec![0usize; slabs];
        let mut outside = 0;
        for (x, v) in frame.x.iter().zip(frame.v.iter()) {
            let y = self.distance(x);
            if !(0.0..=l).contains(&y) {
                outside += 1;
                continue;
            }
            let k = ((y / l * slabs as f64) as usize).min(slabs - 1);
            y_sum[k] += y;
            v_sum[k] += v[self.flow_axis];
            exact_sum[k] += self.velocity(y, frame.t);
            count[k] += 1;
        }
        let bins: Vec<ProfileBin> = (0..slabs)
            .filter(|&k| count[k] > 0)
            .map(|k| {
                let n = count[k] as f64;
                ProfileBin {
                    y: y_sum[k] / n,
                    v: v_sum[k] / n,
                    exact: exact_sum[k] / n,
                    count: count[k],
                }
            })
            .collect();
        let peak = self.peak_speed().abs();
        let err: Vec<f64> = bins.iter().map(|b| (b.v - b.exact).abs() / peak).collect();
        let max = err.iter().copied().fold(0.0, f64::max);
        let rms = if err.is_empty() {
            0.0
        } else {
            (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt()
        };
        let y_centre = 0.5 * l;
        let centre_steady = self.steady(y_centre);
        ChannelProfileErrors {
            t: frame.t,
            bins,
            max,
            rms,
            centre: self.velocity(y_centre, frame.t) / centre_steady,
            outside,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Morris et al. 1997's parameters: L = 1e-3 m, ν = 1e-6 m²/s, F = 1e-4 m/s².
    fn poiseuille() -> ChannelFlow {
        ChannelFlow {
            drive: ChannelDrive::Poiseuille { body_force: 1e-4 },
            nu: 1e-6,
            width: 1e-3,
            lower_plate: 0.0,
            axis: 1,
            flow_axis: 0,
        }
    }

    fn couette() -> ChannelFlow {
        ChannelFlow {
            drive: ChannelDrive::Couette {
                wall_velocity: 2.5e-5,
            },
            ..poiseuille()
        }
    }

    fn ys(flow: &ChannelFlow, n: usize) -> Vec<f64> {
        (0..=n).map(|i| flow.width * i as f64 / n as f64).collect()
    }

    #[test]
    fn steady_profiles_and_peaks() {
        let p = poiseuille();
        assert!((p.peak_speed() - 1.25e-5).abs() < 1e-20);
        assert!((p.steady(5e-4) - p.peak_speed()).abs() < 1e-20);
        assert_eq!(p.steady(0.0), 0.0);
        assert_eq!(p.steady(1e-3), 0.0);
        // ν v'' = −F: a parabola's second difference is exact.
        let (y, d) = (3e-4, 1e-5);
        let lap = (p.steady(y + d) - 2.0 * p.steady(y) + p.steady(y - d)) / (d * d);
        assert!((p.nu * lap + 1e-4).abs() < 1e-9, "{}", p.nu * lap);
        let c = couette();
        assert_eq!(c.peak_speed(), 2.5e-5);
        assert_eq!(c.steady(0.0), 0.0);
        assert!((c.steady(1e-3) - 2.5e-5).abs() < 1e-20);
        assert!((c.steady(2.5e-4) - 6.25e-6).abs() < 1e-20);
    }

    #[test]
    fn late_times_reach_the_steady_profiles() {
        for flow in [poiseuille(), couette()] {
            let peak = flow.peak_speed();
            for y in ys(&flow, 20) {
                // After 5 L²/ν the slowest mode is e^{−5π²} ≈ 4e-22 of the peak.
                let late = flow.velocity(y, 5.0 * flow.diffusion_time());
                assert!((late - flow.steady(y)).abs() <= 1e-15 * peak, "{y}: {late}");
            }
            // The approach is the slowest mode's e^{−π² νt/L²}, at the rate it should be.
            let t = 0.5 * flow.diffusion_time();
            let y = 0.5 * flow.width;
            let gap = flow.steady(y) - flow.velocity(y, t);
            let gap2 = flow.steady(y) - flow.velocity(y, t + 0.1 * flow.diffusion_time());
            assert!(
                (gap2 / gap - (-0.1 * PI * PI).exp()).abs() < 1e-6,
                "{}",
                gap2 / gap
            );
        }
    }

    #[test]
    fn start_from_rest() {
        for flow in [poiseuille(), couette()] {
            let peak = flow.peak_speed();
            for y in ys(&flow, 20) {
                let v0 = flow.velocity(y, 0.0);
                let expected = if y >= flow.width { flow.steady(y) } else { 0.0 };
                assert_eq!(v0, expected, "{y}");
            }
            // Just after the start the interior is still (almost) at rest: at νt/L² = 1e-6 the
            // momentum has diffused about 2·sqrt(νt) = 2e-3 L from the plates.
            let t = 1e-6 * flow.diffusion_time();
            for y in ys(&flow, 20).into_iter().skip(1).take(19) {
                let v = flow.velocity(y, t);
                let expected = match flow.drive {
                    // The body force accelerates the interior uniformly: v = F t.
                    ChannelDrive::Poiseuille { body_force } => body_force * t,
                    ChannelDrive::Couette { .. } => 0.0,
                };
                assert!(
                    (v - expected).abs() < 1e-11 * peak,
                    "{y}: {v} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn series_at_t0_converge_to_rest() {
        // At t = 0 the truncated series are the steady profile minus its partial sine series.
        let p = poiseuille();
        let peak = p.peak_speed();
        let mut last = f64::INFINITY;
        for terms in [10, 40, 160, 640] {
            let err = ys(&p, 50)
                .iter()
                .map(|&y| p.velocity_terms(y, 0.0, terms).abs())
                .fold(0.0, f64::max);
            // Tail Σ_{j>2N} 32/(π³ j³) ≤ 4/(π³ N²) of the peak (coefficients ∝ j⁻³).
            let bound = 4.0 / (PI.powi(3) * (terms * terms) as f64) * peak;
            assert!(err <= bound, "{terms}: {err} > {bound}");
            assert!(err < last / 10.0, "{terms}: {err} vs {last}");
            last = err;
        }
        // Couette's coefficients fall as 1/n only: pointwise convergence, ~ 1/N away from y = L.
        let c = couette();
        let mut last = f64::INFINITY;
        for terms in [100, 1000, 10000] {
            let err = [0.1, 0.3, 0.5, 0.7]
                .iter()
                .map(|&f| c.velocity_terms(f * c.width, 0.0, terms).abs())
                .fold(0.0, f64::max);
            assert!(err < last / 5.0, "{terms}: {err} vs {last}");
            assert!(err < 10.0 / terms as f64 * c.peak_speed(), "{terms}: {err}");
            last = err;
        }
    }

    #[test]
    fn the_summed_series_is_converged() {
        for flow in [poiseuille(), couette()] {
            let peak = flow.peak_speed();
            for tau in [1e-4, 1e-3, 0.01, 0.1, 1.0] {
                let t = tau * flow.diffusion_time();
                for y in ys(&flow, 16) {
                    let auto = flow.velocity(y, t);
                    let many = flow.velocity_terms(y, t, 20_000);
                    assert!(
                        (auto - many).abs() < 1e-12 * peak,
                        "{tau} {y}: {auto} {many}"
                    );
                }
            }
        }
    }

    #[test]
    fn images_and_series_agree_where_both_converge() {
        for flow in [poiseuille(), couette()] {
            let peak = flow.peak_speed();
            // c = π²τ from 0.05 to 3: both sums converge there, by different routes.
            for tau in [0.005, 0.02, 0.05, 0.1, 0.3] {
                let t = tau * flow.diffusion_time();
                for y in ys(&flow, 16) {
                    let images = flow.velocity_images(y, t);
                    let series = flow.velocity_terms(y, t, 20_000);
                    assert!(
                        (images - series).abs() < 1e-12 * peak,
                        "{tau} {y}: images {images}, series {series}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_vanishing_viscosity_is_summed_at_once() {
        // ν = 1e-35 (a fuzzed case): the sine series would need ~1e13 terms. At νt/L² ≈ 1e-29 the
        // viscous layers are 1e-14 L thick: the interior of a Poiseuille channel accelerates
        // freely (v = F t), the Couette fluid has not moved, and the plates hold their speeds.
        let f = 1e-4;
        let p = ChannelFlow {
            nu: 1e-35,
            ..poiseuille()
        };
        let c = ChannelFlow {
            nu: 1e-35,
            ..couette()
        };
        let t = 0.5;
        for frac in [0.01, 0.3, 0.5, 0.99] {
            let y = frac * p.width;
            let body_force = match p.drive {
                ChannelDrive::Poiseuille { body_force } => body_force,
                ChannelDrive::Couette { .. } => unreachable!(),
            };
            assert!(
                (p.velocity(y, t) - body_force * t).abs() < 1e-12 * body_force * t,
                "{frac}"
            );
            assert_eq!(c.velocity(frac * c.width, t), 0.0, "{frac}");
        }
        assert!(p.velocity(0.0, t).abs() < 1e-12 * f * t);
        let top = c.velocity(c.width, t);
        assert!(
            (top - c.peak_speed()).abs() < 1e-15 * c.peak_speed(),
            "{top}"
        );
    }

    #[test]
    fn the_series_solve_the_diffusion_equation_with_its_boundary_conditions() {
        for flow in [poiseuille(), couette()] {
            let peak = flow.peak_speed();
            let f = match flow.drive {
                ChannelDrive::Poiseuille { body_force } => body_force,
                ChannelDrive::Couette { .. } => 0.0,
            };
            let tl = flow.diffusion_time();
            for tau in [0.02, 0.05, 0.2] {
                let t = tau * tl;
                for frac in [0.1, 0.25, 0.5, 0.8] {
                    let y = frac * flow.width;
                    // ∂v/∂t = ν ∂²v/∂y² + F, by central differences.
                    let (dt, dy) = (1e-5 * tl, 2e-4 * flow.width);
                    let dv_dt = (flow.velocity(y, t + dt) - flow.velocity(y, t - dt)) / (2.0 * dt);
                    let lap = (flow.velocity(y + dy, t) - 2.0 * flow.velocity(y, t)
                        + flow.velocity(y - dy, t))
                        / (dy * dy);
                    let residual = (dv_dt - flow.nu * lap - f) * tl / peak;
                    assert!(residual.abs() < 1e-4, "{tau} {frac}: {residual}");
                }
                assert!(flow.velocity(0.0, t).abs() < 1e-15 * peak);
                let top = flow.velocity(flow.width, t) - flow.steady(flow.width);
                assert!(top.abs() < 1e-12 * peak, "{top}");
            }
        }
    }

    #[test]
    fn profile_errors_of_an_exact_frame_vanish_and_a_bias_shows() {
        let flow = ChannelFlow {
            lower_plate: -2.0,
            ..couette()
        };
        let t = 0.1 * flow.diffusion_time();
        let n = 40;
        let dy = flow.width / n as f64;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..n {
            for j in 0..5 {
                let y = (i as f64 + 0.5) * dy;
                frame
                    .x
                    .to_mut()
                    .push([j as f64 * dy, flow.lower_plate + y, 0.0]);
                frame.v.to_mut().push([flow.velocity(y, t), 0.0, 0.0]);
            }
        }
        let e = flow.errors(&frame, 20);
        assert_eq!(e.bins.len(), 20);
        assert!(e.bins.iter().all(|b| b.count == 10));
        assert!(e.max < 1e-12 && e.outside == 0, "{e:?}");
        // Centre line of Couette at 0.1 L²/ν: 1 − (4/π) e^{−0.1π²} + … ≈ 0.525 of V0/2.
        assert!((e.centre - 0.525).abs() < 5e-3, "{}", e.centre);
        // A particle's error shows in its slab only, diluted by the slab's count.
        frame.v.to_mut()[0][0] += 0.1 * flow.peak_speed();
        frame.x.to_mut().push([0.0, flow.lower_plate - 1e-9, 0.0]);
        frame.v.to_mut().push([0.0; 3]);
        let e = flow.errors(&frame, 20);
        assert!((e.max - 0.01).abs() < 1e-9, "{}", e.max);
        assert_eq!(e.outside, 1);
    }
}
