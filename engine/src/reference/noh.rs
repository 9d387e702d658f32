//! Noh's implosion (Noh 1987, J. Comput. Phys. 72, 78): cold gas of density `ρ0` streams into
//! a point at speed `w`. It stagnates behind a shock moving out at `D = (γ−1) w / 2`, where
//! the density is `ρ0 ((γ+1)/(γ−1))^d` (16 in 2D and 64 in 3D for γ = 5/3); ahead of it the
//! converging flow compresses the gas geometrically: `ρ = ρ0 (1 + w t / r)^{d−1}`.
//!
//! Every scheme with artificial viscosity heats the gas next to the point too much when the
//! shock forms ("wall heating", Noh 1987 §4): the density there falls short of the plateau.
//! [`NohErrors`] measures the plateau away from the point, and that deficit at it.

use crate::scene::Frame;

/// The implosion at `centre` (padded to 3 components).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noh {
    pub gamma: f64,
    pub dimension: usize,
    pub speed: f64,
    pub rho0: f64,
    pub centre: [f64; 3],
}

/// A frame against the Noh solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NohErrors {
    /// Mean particle density over `0.3 R ≤ r ≤ 0.8 R`, R the exact shock radius: the plateau
    /// away from the point and from the smeared shock.
    pub plateau_density: f64,
    pub exact_plateau_density: f64,
    /// `(plateau − exact) / exact`.
    pub plateau_error: f64,
    /// `1 − ρ̄/ρ_plateau` over the particles within 0.1 R (or the nearest one): the wall
    /// heating.
    pub central_deficit: f64,
    /// Particle mean of `|ρ − ρ_exact(r)| / ρ_plateau` over `r ≤ 1.5 R`.
    pub l1_density: f64,
}

impl Noh {
    pub fn shock_radius(&self, t: f64) -> f64 {
        0.5 * (self.gamma - 1.0) * self.speed * t
    }

    pub fn plateau_density(&self) -> f64 {
        self.rho0 * ((self.gamma + 1.0) / (self.gamma - 1.0)).powi(self.dimension as i32)
    }

    /// The exact density at distance `r` from the centre at time `t`.
    pub fn density(&self, r: f64, t: f64) -> f64 {
        if r < self.shock_radius(t) {
            self.plateau_density()
        } else {
            self.rho0 * (1.0 + self.speed * t / r).powi(self.dimension as i32 - 1)
        }
    }

    /// The plateau, the wall heating and the L1 error of `frame`.
    pub fn errors(&self, frame: &Frame) -> NohErrors {
        let t = frame.t;
        let big_r = self.shock_radius(t);
        let plateau = self.plateau_density();
        let radius = |x: &[f64; 3]| {
            (0..3)
                .map(|k| (x[k] - self.centre[k]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let (mut sum, mut n) = (0.0, 0usize);
        let (mut central, mut nc) = (0.0, 0usize);
        let (mut l1, mut nl) = (0.0, 0usize);
        let mut nearest = (f64::INFINITY, f64::NAN);
        for (x, &rho) in frame.x.iter().zip(frame.rho.iter()) {
            let r = radius(x);
            if (0.3 * big_r..=0.8 * big_r).contains(&r) {
                sum += rho;
                n += 1;
            }
            if r <= 0.1 * big_r {
                central += rho;
                nc += 1;
            }
            if r < nearest.0 {
                nearest = (r, rho);
            }
            if r <= 1.5 * big_r {
                l1 += (rho - self.density(r, t)).abs() / plateau;
                nl += 1;
            }
        }
        let plateau_density = sum / n.max(1) as f64;
        let central = if nc > 0 {
            central / nc as f64
        } else {
            nearest.1
        };
        NohErrors {
            plateau_density,
            exact_plateau_density: plateau,
            plateau_error: (plateau_density - plateau) / plateau,
            central_deficit: 1.0 - central / plateau,
            l1_density: l1 / nl.max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_2d_plateau_is_16_and_the_shock_moves_at_a_third() {
        let noh = Noh {
            gamma: 5.0 / 3.0,
            dimension: 2,
            speed: 1.0,
            rho0: 1.0,
            centre: [0.0; 3],
        };
        assert!((noh.plateau_density() - 16.0).abs() < 1e-12);
        assert!((noh.shock_radius(0.6) - 0.2).abs() < 1e-12);
        // Ahead of the shock at r = 0.4, t = 0.6: 1 + 0.6/0.4 = 2.5.
        assert!((noh.density(0.4, 0.6) - 2.5).abs() < 1e-12);
        // Mass balance across the shock: inflow ρ w (1 + w t/R)^{d-1}... at R = wt/3 the
        // pre-shock density is 4, and 4·(w + D) = 16·D with D = 1/3.
        let pre = noh.density(0.2 + 1e-12, 0.6);
        assert!((pre * (1.0 + 1.0 / 3.0) - 16.0 / 3.0).abs() < 1e-9);
    }
}
