//! The Sedov–Taylor point explosion (Sedov 1959, *Similarity and Dimensional Methods in
//! Mechanics*, ch. IV; Taylor 1950): an energy `E` released at a point of a cold uniform gas of
//! density `ρ0` drives a strong shock to
//!
//! `R(t) = ξ0 (E t² / ρ0)^{1/(d+2)}`.
//!
//! Behind it the flow is self-similar in `λ = r/R`: with `α = 2/(d+2)`,
//! `v = (r/t) V(λ)`, `ρ = ρ0 G(λ)`, `c² = (r/t)² Z(λ)`. The Euler equations in `x = ln λ`
//! become three linear equations for `(ln G)', V', Z'` (′ = d/dx):
//!
//! ```text
//! (V−α) (ln G)' + V'                    = −d V                  (mass)
//! (Z/γ) (ln G)' + (V−α) V' + Z'/γ       = V − V² − 2Z/γ         (momentum)
//! (V−α)(1−γ) (ln G)' + (V−α) Z'/Z       = 2 − 2V                (entropy)
//! ```
//!
//! integrated inwards from the strong-shock (Rankine–Hugoniot) values at `λ = 1`:
//! `G = (γ+1)/(γ−1)`, `V = 2α/(γ+1)`, `Z = 2γ(γ−1)α²/(γ+1)²`. The energy integral then fixes
//! `ξ0 = (S_d I)^{−1/(d+2)}`, `I = ∫₀¹ G λ^{d+1} (V²/2 + Z/(γ(γ−1))) dλ`, `S_d` the area of the
//! unit sphere (2, 2π, 4π). This reproduces the tabulated ξ0 (Kamm & Timmes 2007, LA-UR-07-2849):
//! 1.15167 (3D, γ = 5/3), 1.03278 (3D, 1.4), 1.15379 (2D, 5/3), 1.00402 (2D, 1.4).

use nalgebra::{Matrix3, Vector3};

/// Steps of the classical Runge–Kutta integration per unit of `ln λ`, and how far in it goes:
/// `λ ≥ e^{−14}` ≈ 8e-7, where the integrand of the energy integral is negligible.
const STEPS_PER_UNIT: usize = 1500;
const LN_LAMBDA_MIN: f64 = -14.0;

/// The self-similar solution for one adiabatic index and dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct SedovSolution {
    pub gamma: f64,
    pub dimension: usize,
    /// The similarity constant of the shock radius.
    pub xi0: f64,
    /// `(λ, G, V, Z)` from the centre outwards, ending at the shock `λ = 1`.
    profile: Vec<[f64; 4]>,
}

/// Why a Sedov solution could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SedovError {
    #[error("the Sedov–Taylor solution needs dimension 1, 2 or 3, got {0}")]
    Dimension(usize),
    #[error("the Sedov–Taylor solution needs gamma > 1, got {0}")]
    Gamma(f64),
    #[error("the Sedov–Taylor similarity equations are singular at λ = {0} for this gamma")]
    Singular(f64),
}

fn rates(y: &Vector3<f64>, gamma: f64, d: f64) -> Option<Vector3<f64>> {
    let alpha = 2.0 / (d + 2.0);
    let (v, z) = (y[1], y[2]);
    let w = v - alpha;
    let m = Matrix3::new(
        w,
        1.0,
        0.0,
        z / gamma,
        w,
        1.0 / gamma,
        w * (1.0 - gamma),
        0.0,
        w / z,
    );
    let b = Vector3::new(-d * v, v - v * v - 2.0 * z / gamma, 2.0 - 2.0 * v);
    m.lu().solve(&b).filter(|s| s.iter().all(|x| x.is_finite()))
}

impl SedovSolution {
    /// Integrates the similarity equations for `gamma` in `dimension` dimensions.
    pub fn new(gamma: f64, dimension: usize) -> Result<Self, SedovError> {
        if !(1..=3).contains(&dimension) {
            return Err(SedovError::Dimension(dimension));
        }
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(SedovError::Gamma(gamma));
        }
        let d = dimension as f64;
        let alpha = 2.0 / (d + 2.0);
        // y = (ln G, V, Z) at the shock.
        let mut y = Vector3::new(
            ((gamma + 1.0) / (gamma - 1.0)).ln(),
            2.0 * alpha / (gamma + 1.0),
            2.0 * gamma * (gamma - 1.0) * alpha * alpha / ((gamma + 1.0) * (gamma + 1.0)),
        );
        let n = (-LN_LAMBDA_MIN * STEPS_PER_UNIT as f64) as usize;
        let h = LN_LAMBDA_MIN / n as f64;
        // Energy integrand in x = ln λ: G λ^{d+2} (V²/2 + Z/(γ(γ−1))).
        let integrand = |x: f64, y: &Vector3<f64>| {
            y[0].exp()
                * (x * (d + 2.0)).exp()
                * (0.5 * y[1] * y[1] + y[2] / (gamma * (gamma - 1.0)))
        };
        let mut profile = Vec::with_capacity(n + 1);
        profile.push([1.0, y[0].exp(), y[1], y[2]]);
        let mut integral = 0.0;
        let mut x = 0.0;
        let mut f_prev = integrand(x, &y);
        for _ in 0..n {
            let singular = || SedovError::Singular(x.exp());
            let k1 = rates(&y, gamma, d).ok_or_else(singular)?;
            let k2 = rates(&(y + 0.5 * h * k1), gamma, d).ok_or_else(singular)?;
            let k3 = rates(&(y + 0.5 * h * k2), gamma, d).ok_or_else(singular)?;
            let k4 = rates(&(y + h * k3), gamma, d).ok_or_else(singular)?;
            y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            x += h;
            let f = integrand(x, &y);
            integral += -h * 0.5 * (f_prev + f);
            f_prev = f;
            profile.push([x.exp(), y[0].exp(), y[1], y[2]]);
        }
        profile.reverse();
        let sphere = match dimension {
            1 => 2.0,
            2 => 2.0 * std::f64::consts::PI,
            _ => 4.0 * std::f64::consts::PI,
        };
        Ok(SedovSolution {
            gamma,
            dimension,
            xi0: (sphere * integral).powf(-1.0 / (d + 2.0)),
            profile,
        })
    }

    /// Column `k` of the profile (1 G, 2 V, 3 Z) at `λ ≤ 1`, linearly interpolated.
    fn interpolate(&self, lambda: f64, k: usize) -> f64 {
        let i = self.profile.partition_point(|p| p[0] < lambda);
        if i == 0 {
            return self.profile[0][k];
        }
        let (a, b) = (
            self.profile[i - 1],
            self.profile[i.min(self.profile.len() - 1)],
        );
        if b[0] == a[0] {
            return b[k];
        }
        a[k] + (lambda - a[0]) / (b[0] - a[0]) * (b[k] - a[k])
    }

    /// `G(λ) = ρ/ρ0` behind the shock (λ ≤ 1), 1 ahead of it.
    pub fn density_ratio(&self, lambda: f64) -> f64 {
        if lambda > 1.0 {
            return 1.0;
        }
        self.interpolate(lambda, 1)
    }

    /// `V(λ)`, the radial speed over `r/t`, behind the shock; 0 ahead of it (gas at rest).
    pub fn speed_ratio(&self, lambda: f64) -> f64 {
        if lambda > 1.0 {
            return 0.0;
        }
        self.interpolate(lambda, 2)
    }

    /// `Z(λ)`, the squared sound speed over `(r/t)²`, behind the shock; 0 ahead of it (the
    /// strong-shock limit: cold gas).
    pub fn sound_speed_ratio(&self, lambda: f64) -> f64 {
        if lambda > 1.0 {
            return 0.0;
        }
        self.interpolate(lambda, 3)
    }
}

/// A point explosion of energy `energy` at `centre` in gas of density `rho0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sedov {
    pub solution: SedovSolution,
    pub energy: f64,
    pub rho0: f64,
    /// Padded to 3 components, like frame positions.
    pub centre: [f64; 3],
}

/// A run against the Sedov–Taylor solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SedovErrors {
    /// The radius of the peak of the radially binned density.
    pub shock_radius: f64,
    pub exact_shock_radius: f64,
    /// `(measured − exact) / exact`.
    pub shock_radius_error: f64,
    /// Particle mean of `|ρ − ρ_exact(r)| / ρ0` over the particles within 1.5 R.
    pub l1_density: f64,
    /// Largest `|ρ − ρ_exact(r)| / ρ0` over the same particles.
    pub linf_density: f64,
    /// Particle mean of `|v − v_exact(r) r̂|` over the post-shock speed `2Ṙ/(γ+1)`.
    pub l1_velocity: f64,
    /// Particle mean of `|p − p_exact(r)|` over the post-shock pressure `2ρ0Ṙ²/(γ+1)`.
    pub l1_pressure: f64,
}

impl Sedov {
    /// The exact shock radius at time `t`.
    pub fn shock_radius(&self, t: f64) -> f64 {
        let d = self.solution.dimension as f64;
        self.solution.xi0 * (self.energy * t * t / self.rho0).powf(1.0 / (d + 2.0))
    }

    /// The exact density at distance `r` from the centre at time `t` (> 0).
    pub fn density(&self, r: f64, t: f64) -> f64 {
        self.rho0 * self.solution.density_ratio(r / self.shock_radius(t))
    }

    /// The exact radial speed `(r/t) V(λ)` at distance `r` at time `t` (> 0).
    pub fn radial_speed(&self, r: f64, t: f64) -> f64 {
        r / t * self.solution.speed_ratio(r / self.shock_radius(t))
    }

    /// The exact pressure `ρ c²/γ = ρ0 G (r/t)² Z/γ` at distance `r` at time `t` (> 0).
    pub fn pressure(&self, r: f64, t: f64) -> f64 {
        let lambda = r / self.shock_radius(t);
        self.rho0
            * self.solution.density_ratio(lambda)
            * (r / t).powi(2)
            * self.solution.sound_speed_ratio(lambda)
            / self.solution.gamma
    }

    /// The shock speed `Ṙ = 2R/((d+2) t)`.
    fn shock_speed(&self, t: f64) -> f64 {
        2.0 * self.shock_radius(t) / ((self.solution.dimension as f64 + 2.0) * t)
    }

    fn radius(&self, x: &[f64; 3]) -> f64 {
        (0..3)
            .map(|k| (x[k] - self.centre[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// Errors of `frame` (at t > 0); the density is binned in shells `bin` wide.
    pub fn errors(&self, frame: &crate::scene::Frame, bin: f64) -> SedovErrors {
        let t = frame.t;
        let exact = self.shock_radius(t);
        let reach = 1.5 * exact;
        let shells = ((reach / bin).ceil() as usize).max(1);
        let mut sum = vec![0.0; shells];
        let mut count = vec![0usize; shells];
        // Post-shock speed and pressure (Rankine–Hugoniot, strong shock): the scales of the
        // velocity and pressure norms, as ρ0 is the density's.
        let gamma = self.solution.gamma;
        let speed_scale = 2.0 * self.shock_speed(t) / (gamma + 1.0);
        let pressure_scale = 2.0 * self.rho0 * self.shock_speed(t).powi(2) / (gamma + 1.0);
        let (mut l1, mut linf, mut l1_v, mut l1_p, mut n) = (0.0, 0.0f64, 0.0, 0.0, 0usize);
        for (((x, v), rho), p) in frame
            .x
            .iter()
            .zip(frame.v.iter())
            .zip(frame.rho.iter())
            .zip(frame.p.iter())
        {
            let r = self.radius(x);
            if r >= reach {
                continue;
            }
            let k = ((r / bin) as usize).min(shells - 1);
            sum[k] += rho;
            count[k] += 1;
            let e = (rho - self.density(r, t)).abs() / self.rho0;
            l1 += e;
            linf = linf.max(e);
            let vr = self.radial_speed(r, t);
            let dv: f64 = (0..3)
                .map(|k| {
                    let exact = if r > 0.0 {
                        vr * (x[k] - self.centre[k]) / r
                    } else {
                        0.0
                    };
                    (v[k] - exact).powi(2)
                })
                .sum::<f64>()
                .sqrt();
            l1_v += dv / speed_scale;
            l1_p += (p - self.pressure(r, t)).abs() / pressure_scale;
            n += 1;
        }
        let peak = (0..shells)
            .filter(|&k| count[k] > 0)
            .max_by(|&a, &b| (sum[a] / count[a] as f64).total_cmp(&(sum[b] / count[b] as f64)))
            .unwrap_or(0);
        let shock_radius = (peak as f64 + 0.5) * bin;
        SedovErrors {
            shock_radius,
            exact_shock_radius: exact,
            shock_radius_error: (shock_radius - exact) / exact,
            l1_density: l1 / n.max(1) as f64,
            linf_density: linf,
            l1_velocity: l1_v / n.max(1) as f64,
            l1_pressure: l1_p / n.max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Frame;

    #[test]
    fn xi0_matches_the_tabulated_values() {
        // Kamm & Timmes (2007), to the 5 digits they print.
        for (gamma, d, xi0) in [
            (5.0 / 3.0, 3, 1.15167),
            (1.4, 3, 1.03278),
            (5.0 / 3.0, 2, 1.15379),
            (1.4, 2, 1.00402),
        ] {
            let s = SedovSolution::new(gamma, d).unwrap();
            assert!((s.xi0 - xi0).abs() < 1e-5, "γ {gamma} d {d}: {}", s.xi0);
        }
    }

    #[test]
    fn the_profile_has_the_strong_shock_jump_and_an_empty_centre() {
        let s = SedovSolution::new(5.0 / 3.0, 2).unwrap();
        assert!((s.density_ratio(1.0) - 4.0).abs() < 1e-9);
        assert_eq!(s.density_ratio(1.01), 1.0);
        assert!(s.density_ratio(0.1) < 2e-3);
        // Monotone behind the shock.
        let mut last = 0.0;
        for k in 1..=100 {
            let g = s.density_ratio(k as f64 / 100.0);
            assert!(g >= last);
            last = g;
        }
    }

    fn blast() -> Sedov {
        Sedov {
            solution: SedovSolution::new(5.0 / 3.0, 2).unwrap(),
            energy: 1.0,
            rho0: 1.0,
            centre: [0.1, -0.2, 0.0],
        }
    }

    #[test]
    fn behind_the_shock_the_speed_and_pressure_are_the_strong_shock_values() {
        let (b, t) = (blast(), 0.1);
        let r = b.shock_radius(t);
        let rdot = 2.0 * r / (4.0 * t);
        let gamma = 5.0 / 3.0;
        let inside = r * (1.0 - 1e-12);
        assert!((b.radial_speed(inside, t) / (2.0 * rdot / (gamma + 1.0)) - 1.0).abs() < 1e-9);
        assert!((b.pressure(inside, t) / (2.0 * rdot * rdot / (gamma + 1.0)) - 1.0).abs() < 1e-9);
        // Ahead of it the gas is cold and at rest.
        assert_eq!(
            (b.radial_speed(1.01 * r, t), b.pressure(1.01 * r, t)),
            (0.0, 0.0)
        );
    }

    /// A lattice around the centre carrying the exact fields, plus `dv` (over the post-shock
    /// speed, tangential) and `dp` (over the post-shock pressure).
    fn exact_frame(b: &Sedov, t: f64, dv: f64, dp: f64) -> Frame<'static> {
        let gamma = b.solution.gamma;
        let rdot = 0.5 * b.shock_radius(t) / t;
        let (us, ps) = (
            2.0 * rdot / (gamma + 1.0),
            2.0 * rdot * rdot / (gamma + 1.0),
        );
        let mut f = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..200 {
            for j in 0..200 {
                let (dx, dy) = (
                    -0.5 + (i as f64 + 0.5) / 200.0,
                    -0.5 + (j as f64 + 0.5) / 200.0,
                );
                let r = (dx * dx + dy * dy).sqrt();
                let vr = b.radial_speed(r, t);
                f.x.to_mut().push([b.centre[0] + dx, b.centre[1] + dy, 0.0]);
                f.v.to_mut().push([
                    vr * dx / r - dv * us * dy / r,
                    vr * dy / r + dv * us * dx / r,
                    0.0,
                ]);
                f.rho.to_mut().push(b.density(r, t));
                f.p.to_mut().push(b.pressure(r, t) + dp * ps);
            }
        }
        f
    }

    #[test]
    fn the_exact_fields_have_no_error_and_the_norms_are_scaled_by_the_post_shock_state() {
        let (b, t) = (blast(), 0.1);
        let e = b.errors(&exact_frame(&b, t, 0.0, 0.0), 0.0025);
        assert!(e.l1_density < 1e-12 && e.linf_density < 1e-12, "{e:?}");
        assert!(e.l1_velocity < 1e-12 && e.l1_pressure < 1e-12, "{e:?}");
        // The binned peak is the shell just inside the exact radius.
        assert!(
            e.shock_radius_error.abs() < 0.0025 / e.exact_shock_radius,
            "{e:?}"
        );
        // A tangential 10 % of the post-shock speed and a 20 % pressure offset everywhere.
        let e = b.errors(&exact_frame(&b, t, 0.1, 0.2), 0.0025);
        assert!((e.l1_velocity - 0.1).abs() < 1e-12, "{e:?}");
        assert!((e.l1_pressure - 0.2).abs() < 1e-12, "{e:?}");
        assert!(e.l1_density < 1e-12, "{e:?}");
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert_eq!(
            SedovSolution::new(1.0, 2).unwrap_err(),
            SedovError::Gamma(1.0)
        );
        assert_eq!(
            SedovSolution::new(1.4, 4).unwrap_err(),
            SedovError::Dimension(4)
        );
    }
}
