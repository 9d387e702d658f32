//! Signal-velocity artificial viscosity of Monaghan 1997 (JCP 136:298, eq. 4.6–4.8):
//!
//! `Π_ab = −(α/2) v_sig w_ab / ρ̄_ab` for approaching pairs (`w_ab = v_ab·r̂_ab < 0`), else 0,
//! `v_sig = c_a + c_b − β w_ab`.
//!
//! Written with the signal speed of a Riemann problem between the two particles, it needs no ε
//! and its energy term is a proper dissipation. α ≈ 1 and β ≈ 2 for shocks.

use crate::lane::Lane;

use crate::forces::pair::{Pair, PairLanes};
use crate::forces::term::PiTerm;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monaghan1997 {
    pub alpha: f64,
    pub beta: f64,
}

impl PiTerm for Monaghan1997 {
    #[inline(always)]
    fn pi<const D: usize>(&self, s: &Pair<D>) -> f64 {
        if s.vr >= 0.0 || s.r2 <= 0.0 {
            return 0.0;
        }
        let w = s.vr / s.r2.sqrt();
        let v_sig = s.c_a + s.c_b - self.beta * w;
        -0.5 * self.alpha * v_sig * w / s.rho_mean
    }

    #[inline(always)]
    fn pi_lanes<L: Lane>(&self, s: &PairLanes<L>) -> L {
        let c = L::splat;
        let w = s.vr / s.r2.sqrt();
        let v_sig = s.c_a + s.c_b - c(self.beta) * w;
        let pi = c(-0.5) * c(self.alpha) * v_sig * w / s.rho_mean;
        let off = s.vr.cmp_ge(L::ZERO) | s.r2.cmp_le(L::ZERO);
        off.blend(L::ZERO, pi)
    }
}
