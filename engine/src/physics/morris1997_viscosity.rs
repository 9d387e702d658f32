//! Laminar viscosity of Morris, Fox & Zhu 1997 (JCP 136:214, eq. 8; docs/numerics.md):
//!
//! `(ν∇²v)_a = Σ_b m_b (μ_a + μ_b) r_ab·∇_a W_ab / (ρ_a ρ_b (r_ab² + ε h̄²)) v_ab`, `μ = ρ ν`.
//!
//! ε only keeps a near-coincident pair finite (coincident particles are refused at set-up).
//! Morris et al. took ε = 0.01, which weakens the operator by r²/(r² + 0.01 h²): by 0.7 % on
//! the Taylor–Green mode of a 50² lattice with the quintic kernel at h = Δx (measured with
//! the operator on the lattice: 0.990 of the exact laplacian, 0.997 without ε), enough to put
//! the vortex's decay 1.5 % behind the exact one by t = 2. We take ε = 0.001.
//!
//! ν is the kinematic viscosity (m²/s). It conserves linear momentum exactly, angular momentum
//! only approximately. Against a wall particle, `v_b` is the no-slip velocity of Adami 2012.

use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;
use crate::vector::Vector;

/// The regularisation ε of `r² + ε h̄²` in the laplacians (this one and EDAC's).
pub const LAPLACIAN_EPSILON: f64 = 0.001;

/// Morris 1997 viscosity with kinematic viscosity ν.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Morris1997 {
    pub nu: f64,
}

impl Morris1997 {
    /// The scalar factor multiplying `v_ab` in the acceleration of `a` (without `m_b`), with
    /// `F̄ = ∂W/∂r` averaged over the pair, so `r_ab·∇_a W̄_ab = r F̄`.
    #[inline(always)]
    pub fn factor<const D: usize>(&self, s: &Pair<D>) -> f64 {
        let (rho_a, rho_b, r2, h_mean) = (s.rho_a, s.rho_b, s.r2, s.h_mean);
        let mu_sum = self.nu * (rho_a + rho_b);
        mu_sum * r2.sqrt() * s.f_mean / (rho_a * rho_b * (r2 + LAPLACIAN_EPSILON * h_mean * h_mean))
    }

    /// The viscosity in one pair loop: against a wall particle, its no-slip velocity
    /// `v_wall[b − n_fluid]` (Adami 2012) when `no_slip`, else nothing.
    pub fn in_loop<'a, const D: usize>(
        &self,
        no_slip: bool,
        v_wall: &'a [Vector<D>],
        n_fluid: usize,
    ) -> Morris1997Loop<'a, D> {
        Morris1997Loop {
            visc: *self,
            no_slip,
            v_wall,
            n_fluid,
        }
    }

    /// The viscous time-step limit `Δt ≤ 0.125 h² / ν`.
    pub fn dt_limit(&self, h: f64) -> f64 {
        0.125 * h * h / self.nu
    }
}

/// The viscosity in one pair loop.
#[derive(Debug, Clone, Copy)]
pub struct Morris1997Loop<'a, const D: usize> {
    visc: Morris1997,
    no_slip: bool,
    v_wall: &'a [Vector<D>],
    n_fluid: usize,
}

impl<const D: usize> PairTerm<D> for Morris1997Loop<'_, D> {
    type Sums = ();
    /// The pair's contribution to `dv_a/dt`, none against a free-slip wall.
    type Gives = Option<Vector<D>>;
    type Rate = ();

    #[inline(always)]
    fn start(&self, _: &Own<D>) {}

    #[inline(always)]
    fn pair(&self, _: &mut (), pair: &Pair<D>) -> Option<Vector<D>> {
        let v_b = if pair.b_is_wall {
            self.no_slip.then(|| self.v_wall[pair.b - self.n_fluid])
        } else {
            Some(pair.v_b)
        };
        v_b.map(|v_b| (pair.m_b * self.visc.factor(pair)) * (pair.v_a - v_b))
    }

    #[inline(always)]
    fn finish(&self, _: (), _: &Own<D>) {}
}
