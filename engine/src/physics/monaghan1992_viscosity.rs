//! Artificial viscosity of Monaghan & Gingold 1983 / Monaghan 1992 (ARA&A 30:543, eq. 4.1–4.2):
//!
//! `Π_ab = (−α c̄_ab μ_ab + β μ_ab²) / ρ̄_ab` for approaching pairs (`v_ab·r_ab < 0`), else 0,
//! `μ_ab = h̄_ab v_ab·r_ab / (r_ab² + ε h̄_ab²)`.
//!
//! α (bulk, ~1 for shocks) and β (von Neumann–Richtmyer, ~2, against interpenetration) are
//! dimensionless; ε ≈ 0.01 keeps μ finite as r → 0. Π has units of P/ρ².

use crate::lane::Lane;

use crate::forces::pair::{Pair, PairLanes};
use crate::forces::term::PiTerm;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monaghan1992 {
    pub alpha: f64,
    pub beta: f64,
    pub epsilon: f64,
}

impl PiTerm for Monaghan1992 {
    #[inline(always)]
    fn pi<const D: usize>(&self, s: &Pair<D>) -> f64 {
        if s.vr >= 0.0 {
            return 0.0;
        }
        let mu = s.h_mean * s.vr / (s.r2 + self.epsilon * s.h_mean * s.h_mean);
        (-self.alpha * s.c_mean * mu + self.beta * mu * mu) / s.rho_mean
    }

    #[inline(always)]
    fn pi_lanes<L: Lane>(&self, s: &PairLanes<L>) -> L {
        let c = L::splat;
        let mu = s.h_mean * s.vr / (s.r2 + c(self.epsilon) * s.h_mean * s.h_mean);
        let pi = (c(-self.alpha) * s.c_mean * mu + c(self.beta) * mu * mu) / s.rho_mean;
        s.vr.cmp_ge(L::ZERO).blend(L::ZERO, pi)
    }
}
