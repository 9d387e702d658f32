//! The switch for the artificial conductivity of Price 2008 (JCP 227:10040, §4.2): each
//! particle carries its own coefficient α_u, raised where the internal energy has a kink (a
//! contact discontinuity) and decaying elsewhere, so the conductivity smooths the pressure
//! blip at a contact without smearing the rest of the flow:
//!
//! `dα_u,a/dt = −(α_u,a − α_u,min)/τ_a + S_a`, `τ_a = h_a/(σ c_a)`,
//! `S_a = h_a |∇²u_a| / sqrt(u_a) · (α_u,max − α_u,a)`,
//!
//! with `∇²u_a = 2 Σ_b (m_b/ρ_b) (u_a − u_b) F̄_ab / |r_ab|` (Brookshaw 1985) and the pair term
//! using `ᾱ_u,ab = ½(α_u,a + α_u,b)`. The factor `(α_u,max − α_u,a)` bounds α_u as in the
//! viscosity switch (Rosswog et al. 2000); `h|∇²u|/sqrt(u)` is a rate, so both terms scale alike.

use super::switch_state::SwitchState;
use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;

/// Coefficients of the switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Price2008Switch {
    /// The floor α_u decays to.
    pub alpha_min: f64,
    /// The ceiling the source drives α_u towards, and α_u at t = 0.
    pub alpha_max: f64,
    /// σ of the decay time `τ = h/(σ c)`.
    pub decay: f64,
}

impl Price2008Switch {
    /// `dα_u/dt` of a particle with coefficient `alpha`, `∇²u` = `laplacian_u`, internal energy
    /// `u`, smoothing length `h` and sound speed `c`.
    #[inline]
    pub fn rate(&self, alpha: f64, laplacian_u: f64, u: f64, h: f64, c: f64) -> f64 {
        let decay = (alpha - self.alpha_min) * self.decay * c / h;
        let source = if u > 0.0 {
            h * laplacian_u.abs() / u.sqrt() * (self.alpha_max - alpha)
        } else {
            0.0
        };
        source - decay
    }

    /// α_u after an explicit step, kept within `[α_min, α_max]`.
    #[inline]
    pub fn clamp(&self, alpha: f64) -> f64 {
        alpha.clamp(self.alpha_min, self.alpha_max)
    }

    /// The state of `total` particles (`n` fluid): α_u = α_max at t = 0.
    pub fn allocate(&self, n: usize, total: usize) -> SwitchState {
        SwitchState::new(n, total, self.alpha_max, (self.alpha_min, self.alpha_max))
    }

    /// The switch in one pair loop, reading every particle's α_u from `state`.
    pub fn in_loop<'a>(&self, state: &'a SwitchState) -> ConductivitySwitchLoop<'a> {
        ConductivitySwitchLoop {
            switch: *self,
            alpha_u: &state.alpha,
        }
    }
}

/// The switch in one pair loop: it gives each pair `ᾱ_u,ab` for the conductivity and sums
/// `∇²u_a` for its source.
#[derive(Debug, Clone, Copy)]
pub struct ConductivitySwitchLoop<'a> {
    switch: Price2008Switch,
    alpha_u: &'a [f64],
}

/// α_u,a and the `∇²u_a` sum of particle a.
#[derive(Debug)]
pub struct ConductivitySwitchSums {
    alpha_a: f64,
    laplacian_u: f64,
}

impl<const D: usize> PairTerm<D> for ConductivitySwitchLoop<'_> {
    type Sums = ConductivitySwitchSums;
    /// `ᾱ_u,ab`.
    type Gives = f64;
    /// `dα_u,a/dt`.
    type Rate = f64;

    #[inline(always)]
    fn start(&self, a: &Own<D>) -> ConductivitySwitchSums {
        ConductivitySwitchSums {
            alpha_a: self.alpha_u[a.index],
            laplacian_u: 0.0,
        }
    }

    #[inline(always)]
    fn pair(&self, s: &mut ConductivitySwitchSums, pair: &Pair<D>) -> f64 {
        // A wall particle has no α_u of its own: the pair takes the fluid's.
        let alpha_b = if pair.b_is_wall {
            s.alpha_a
        } else {
            self.alpha_u[pair.b]
        };
        s.laplacian_u += 2.0 * pair.m_b / pair.rho_b * (pair.u_a - pair.u_b) * pair.f_mean / pair.r;
        0.5 * (s.alpha_a + alpha_b)
    }

    #[inline(always)]
    fn finish(&self, s: ConductivitySwitchSums, a: &Own<D>) -> f64 {
        self.switch.rate(s.alpha_a, s.laplacian_u, a.u, a.h, a.c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SWITCH: Price2008Switch = Price2008Switch {
        alpha_min: 0.0,
        alpha_max: 1.0,
        decay: 0.1,
    };

    #[test]
    fn smooth_energy_lets_alpha_decay_and_a_kink_raises_it() {
        // ∇²u = 0: pure decay with τ = h/(σ c).
        let (h, c) = (0.01, 1.0);
        assert!((SWITCH.rate(0.5, 0.0, 2.0, h, c) + 0.5 * 0.1 * c / h).abs() < 1e-12);
        // A kink: the source is h|∇²u|/sqrt(u)·(α_max − α), whatever the sign of ∇²u.
        let s = SWITCH.rate(0.0, -400.0, 4.0, h, c);
        assert!((s - 0.01 * 400.0 / 2.0).abs() < 1e-12, "{s}");
        assert_eq!(s, SWITCH.rate(0.0, 400.0, 4.0, h, c));
        // No source at the ceiling, and none without internal energy.
        assert!(SWITCH.rate(1.0, 400.0, 4.0, h, c) < 0.0);
        assert_eq!(SWITCH.rate(0.0, 400.0, 0.0, h, c), 0.0);
    }
}
