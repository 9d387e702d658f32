//! Viscosity of Cleary 1998 (Appl. Math. Model. 22:981, eq. 9), used as an artificial viscosity:
//!
//! `Π_ab = −16 μ_a μ_b / (ρ_a ρ_b (μ_a + μ_b)) · v_ab·r_ab / (r_ab² + ε h̄_ab²)`,
//!
//! applied to every pair, with the dynamic viscosity of each particle set from the resolution,
//! `μ_a = α ρ_a c_a h_a / 8`. For identical particles this reduces to Monaghan's linear term
//! `−α c h v_ab·r_ab / (ρ r²)`, so α has the same meaning. The harmonic mean keeps the
//! viscous flux continuous across density jumps.

use crate::lane::Lane;

use crate::forces::pair::{Pair, PairLanes};
use crate::forces::term::PiTerm;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cleary1998 {
    pub alpha: f64,
    pub epsilon: f64,
}

impl PiTerm for Cleary1998 {
    #[inline(always)]
    fn pi<const D: usize>(&self, s: &Pair<D>) -> f64 {
        let mu_a = 0.125 * self.alpha * s.rho_a * s.c_a * s.h_a;
        let mu_b = 0.125 * self.alpha * s.rho_b * s.c_b * s.h_b;
        let sum = mu_a + mu_b;
        if sum <= 0.0 {
            return 0.0;
        }
        -16.0 * mu_a * mu_b / (s.rho_a * s.rho_b * sum) * s.vr
            / (s.r2 + self.epsilon * s.h_mean * s.h_mean)
    }

    #[inline(always)]
    fn pi_lanes<L: Lane>(&self, s: &PairLanes<L>) -> L {
        let c = L::splat;
        let mu_a = c(0.125) * c(self.alpha) * s.rho_a * s.c_a * s.h_a;
        let mu_b = c(0.125) * c(self.alpha) * s.rho_b * s.c_b * s.h_b;
        let sum = mu_a + mu_b;
        let pi = c(-16.0) * mu_a * mu_b / (s.rho_a * s.rho_b * sum) * s.vr
            / (s.r2 + c(self.epsilon) * s.h_mean * s.h_mean);
        sum.cmp_le(L::ZERO).blend(L::ZERO, pi)
    }
}
