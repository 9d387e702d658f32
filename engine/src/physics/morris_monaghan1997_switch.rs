//! The artificial-viscosity switch of Morris & Monaghan 1997 (JCP 136:41, eq. 8–10): each
//! particle carries its own viscosity coefficient α_a, which a compression raises and which
//! decays back to a floor elsewhere,
//!
//! `dα_a/dt = −(α_a − α_min)/τ_a + S_a`, `τ_a = h_a/(σ c_a)`, `S_a = max(−∇·v_a, 0)·(α_max − α_a)`,
//!
//! with the pair viscosity using `ᾱ_ab = ½(α_a + α_b)` in place of its constant α. The factor
//! `(α_max − α_a)` on the source is Rosswog et al. 2000's (A&A 360:171), which bounds α by α_max
//! without a clip; Morris & Monaghan's own source is `max(−∇·v, 0)`. Behind a shock and in
//! smooth flow α falls to α_min within a few τ, so the dissipation stays where it is needed.

use super::switch_state::SwitchState;
use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;

/// Coefficients of the switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorrisMonaghan1997 {
    /// The floor α decays to (Morris & Monaghan: 0.1).
    pub alpha_min: f64,
    /// The ceiling the source drives α towards, and α at t = 0.
    pub alpha_max: f64,
    /// σ of the decay time `τ = h/(σ c)` (Morris & Monaghan: 0.1 to 0.2).
    pub decay: f64,
}

impl MorrisMonaghan1997 {
    /// `dα/dt` of a particle with coefficient `alpha`, velocity divergence `div_v`, smoothing
    /// length `h` and sound speed `c`.
    #[inline]
    pub fn rate(&self, alpha: f64, div_v: f64, h: f64, c: f64) -> f64 {
        let decay = (alpha - self.alpha_min) * self.decay * c / h;
        let source = (-div_v).max(0.0) * (self.alpha_max - alpha);
        source - decay
    }

    /// α after an explicit step, kept within `[α_min, α_max]` (an explicit step across a strong
    /// shock can overshoot the bound that the exact equation keeps).
    #[inline]
    pub fn clamp(&self, alpha: f64) -> f64 {
        alpha.clamp(self.alpha_min, self.alpha_max)
    }

    /// The state of `total` particles (`n` fluid): α = α_max at t = 0.
    pub fn allocate(&self, n: usize, total: usize) -> SwitchState {
        SwitchState::new(n, total, self.alpha_max, (self.alpha_min, self.alpha_max))
    }

    /// The switch in one pair loop, reading every particle's α from `state`.
    pub fn in_loop<'a>(&self, state: &'a SwitchState) -> ViscositySwitchLoop<'a> {
        ViscositySwitchLoop {
            switch: *self,
            alpha: &state.alpha,
        }
    }
}

/// The switch in one pair loop: it gives each pair `ᾱ_ab` for the viscosity and sums
/// `Σ_b m_b v_ab·∇_a W̄_ab = −ρ_a ∇·v_a` for its source.
#[derive(Debug, Clone, Copy)]
pub struct ViscositySwitchLoop<'a> {
    switch: MorrisMonaghan1997,
    alpha: &'a [f64],
}

/// α_a and the compression sum of particle a.
#[derive(Debug)]
pub struct ViscositySwitchSums {
    alpha_a: f64,
    compression: f64,
}

impl<const D: usize> PairTerm<D> for ViscositySwitchLoop<'_> {
    type Sums = ViscositySwitchSums;
    /// `ᾱ_ab`.
    type Gives = f64;
    /// `dα_a/dt`.
    type Rate = f64;

    #[inline(always)]
    fn start(&self, a: &Own<D>) -> ViscositySwitchSums {
        ViscositySwitchSums {
            alpha_a: self.alpha[a.index],
            compression: 0.0,
        }
    }

    #[inline(always)]
    fn pair(&self, s: &mut ViscositySwitchSums, pair: &Pair<D>) -> f64 {
        s.compression += pair.m_b * pair.f_mean * pair.vr_over_r;
        // A wall particle has no α of its own: the pair takes the fluid's.
        let alpha_b = if pair.b_is_wall {
            s.alpha_a
        } else {
            self.alpha[pair.b]
        };
        0.5 * (s.alpha_a + alpha_b)
    }

    #[inline(always)]
    fn finish(&self, s: ViscositySwitchSums, a: &Own<D>) -> f64 {
        self.switch
            .rate(s.alpha_a, -s.compression / a.rho, a.h, a.c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SWITCH: MorrisMonaghan1997 = MorrisMonaghan1997 {
        alpha_min: 0.1,
        alpha_max: 1.0,
        decay: 0.1,
    };

    #[test]
    fn decays_to_the_floor_with_time_constant_h_over_sigma_c() {
        // Without compression, α − α_min decays exponentially with τ = h/(σ c) = 10 here.
        let (h, c, tau) = (1.0, 1.0, 10.0);
        let mut alpha = 1.0;
        let dt = 1e-3;
        for _ in 0..(tau / dt) as usize {
            alpha += dt * SWITCH.rate(alpha, 0.0, h, c);
        }
        let expected = 0.1 + 0.9 * (-1.0f64).exp();
        assert!((alpha - expected).abs() < 1e-4, "{alpha} vs {expected}");
        // Expansion is no source.
        assert!(SWITCH.rate(0.1, 5.0, h, c) == 0.0);
    }

    #[test]
    fn compression_drives_alpha_to_the_ceiling_and_no_further() {
        // Strong compression, weak decay: α settles where source and decay balance, below α_max.
        let (h, c) = (1.0, 1.0);
        let mut alpha = 0.1;
        for _ in 0..100_000 {
            alpha = SWITCH.clamp(alpha + 1e-3 * SWITCH.rate(alpha, -100.0, h, c));
        }
        let balance = (100.0 * 1.0 + 0.1 * 0.1) / (100.0 + 0.1);
        assert!((alpha - balance).abs() < 1e-9, "{alpha} vs {balance}");
        assert!(alpha < SWITCH.alpha_max);
    }
}
