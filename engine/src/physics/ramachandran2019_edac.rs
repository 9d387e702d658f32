//! The entropically damped artificial compressibility (EDAC) scheme of Ramachandran & Puri
//! (2019), Computers & Fluids 179, 579, for weakly compressible liquids.
//!
//! The pressure is a particle variable of its own, not a function of the density. It evolves by
//! the artificial-compressibility equation with a diffusion that damps its acoustic noise:
//!
//! `dp_a/dt = −ρ_a c0² (∇·v)_a + ν_e (∇²p)_a`, `ν_e = α c0 h / 8`,
//!
//! `(∇·v)_a = −Σ_b (m_b/ρ_b) v_ab·∇_a W_ab`, `(∇²p)_a` in the Morris (1997) form.
//!
//! Why it helps: with the Tait equation, a 1 % error of the summation density on a distorted
//! lattice becomes a spurious pressure c0² δρ that, at c0 = 10 U, is as large as the flow's own
//! pressure (the Taylor–Green vortex breaks up so). EDAC's pressure only sees the velocity
//! divergence. Internal flows also take the mean pressure of each particle's neighbourhood out
//! of its pressure gradient (`p_a − p̄_a`, `p_b − p̄_a`), which removes the gradient's error on an
//! irregular lattice where the pressure level is large against its variation.

use super::morris1997_viscosity::LAPLACIAN_EPSILON;
use super::state::{Rated, TermState};
use crate::checkpoint::StateVisitor;
use crate::error::EngineError;
use crate::forces::pair::{Own, Pair};
use crate::forces::term::PairTerm;
use crate::vector::Vector;

/// EDAC with damping coefficient α (Ramachandran & Puri recommend 0.5) and sound speed c0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edac {
    pub alpha: f64,
    pub c0: f64,
}

impl Edac {
    /// The pressure diffusivity ν_e = α c0 h / 8.
    #[inline]
    pub fn diffusivity(&self, h: f64) -> f64 {
        self.alpha * self.c0 * h / 8.0
    }

    /// The pair's contribution to `dp_a/dt`, with `v_ab·∇_a W̄_ab = F̄ v_ab·r_ab / r` and
    /// `r_ab·∇_a W̄_ab = r F̄`.
    #[inline(always)]
    pub fn dp<const D: usize>(&self, s: &Pair<D>) -> f64 {
        let (m_b, rho_a, rho_b, r2, f_mean, h_mean) =
            (s.m_b, s.rho_a, s.rho_b, s.r2, s.f_mean, s.h_mean);
        let v_grad_w = f_mean * s.vr_over_r;
        let compression = rho_a * self.c0 * self.c0 * (m_b / rho_b) * v_grad_w;
        // Morris's laplacian with the pair's harmonic mean of ν_e ρ, as for the viscosity.
        let nu = self.diffusivity(h_mean);
        let diffusion = m_b * nu * (rho_a + rho_b) * r2.sqrt() * f_mean
            / (rho_a * rho_b * (r2 + LAPLACIAN_EPSILON * h_mean * h_mean))
            * (s.p_a - s.p_b);
        compression + diffusion
    }

    /// The state of `n` fluid particles.
    pub fn allocate(&self, n: usize) -> EdacState {
        EdacState { dp: vec![0.0; n] }
    }

    /// EDAC in one pair loop, with `unit` = `1/(Ω ρ²)` of every particle, the pressure
    /// factor of a unit pressure.
    pub fn in_loop<'a>(&self, unit: &'a [f64]) -> EdacLoop<'a> {
        EdacLoop { edac: *self, unit }
    }
}

/// `dp/dt` of each fluid particle from the last pair loop; the integrators advance the
/// particles' pressure by it.
#[derive(Debug, Clone, PartialEq)]
pub struct EdacState {
    pub dp: Vec<f64>,
}

impl<const D: usize> TermState<D> for EdacState {
    /// The particles' pressure, by dp/dt.
    fn rated<'a>(&'a mut self, pressure: &mut Option<&'a mut [f64]>) -> Option<Rated<'a>> {
        let n = self.dp.len();
        pressure.take().map(|p| Rated {
            value: &mut p[..n],
            rate: &self.dp,
            bounds: None,
        })
    }

    fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        visitor.reals("dp", 1, &mut self.dp)
    }

    fn lengths_fit(&self, n_fluid: usize, _: usize) -> bool {
        self.dp.len() == n_fluid
    }

    fn bytes(&self) -> usize {
        self.dp.capacity() * std::mem::size_of::<f64>()
    }
}

/// EDAC in one pair loop.
#[derive(Debug, Clone, Copy)]
pub struct EdacLoop<'a> {
    edac: Edac,
    unit: &'a [f64],
}

/// What EDAC sums over a's pairs: `dp_a/dt`, the neighbourhood's pressure sum and count, and
/// the gradient of a unit pressure `Σ_b m_b (g_a ∇W_a + g_b ∇W_b)`, `g = 1/(Ω ρ²)`, that the
/// mean pressure p̄_a scales.
#[derive(Debug)]
pub struct EdacSums<const D: usize> {
    unit_a: f64,
    dp: f64,
    p_sum: f64,
    p_count: u32,
    unit_gradient: Vector<D>,
}

impl<const D: usize> PairTerm<D> for EdacLoop<'_> {
    type Sums = EdacSums<D>;
    type Gives = ();
    /// The mean pressure's contribution to `dv_a/dt` (none without neighbours), and `dp_a/dt`.
    type Rate = (Option<Vector<D>>, f64);

    #[inline(always)]
    fn start(&self, a: &Own<D>) -> EdacSums<D> {
        EdacSums {
            unit_a: self.unit[a.index],
            dp: 0.0,
            p_sum: 0.0,
            p_count: 0,
            unit_gradient: Vector::zeros(),
        }
    }

    #[inline(always)]
    fn neighbour(&self, s: &mut EdacSums<D>, p_b: f64) {
        s.p_sum += p_b;
        s.p_count += 1;
    }

    #[inline(always)]
    fn pair(&self, s: &mut EdacSums<D>, pair: &Pair<D>) {
        let unit_b = self.unit[pair.b];
        s.unit_gradient +=
            (pair.m_b * (s.unit_a * pair.dwa + unit_b * pair.dwb) * pair.inv_r) * pair.r_ab;
        s.dp += self.edac.dp(pair);
    }

    #[inline(always)]
    fn finish(&self, s: EdacSums<D>, _: &Own<D>) -> (Option<Vector<D>>, f64) {
        // p − p̄_a in place of p on both sides of the pressure gradient.
        let mean = (s.p_count > 0).then(|| (s.p_sum / f64::from(s.p_count)) * s.unit_gradient);
        (mean, s.dp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair approaching (v_ab·∇W > 0: compression) raises the pressure; a higher pressure of a
    /// than of b at rest diffuses down (F < 0 for a decreasing kernel).
    #[test]
    fn compression_raises_and_diffusion_smooths_the_pressure() {
        let e = Edac {
            alpha: 0.5,
            c0: 10.0,
        };
        // m_b = ρ_a = ρ_b = 1, r² = 0.01, F̄ = −2, h̄ = 0.1; v_ab·∇W̄ = F̄ v_ab·r_ab / r = 0.3.
        let pair = |p_a, p_b, vr_over_r| Pair::<2> {
            m_b: 1.0,
            rho_a: 1.0,
            rho_b: 1.0,
            p_a,
            p_b,
            vr_over_r,
            r2: 0.01,
            f_mean: -2.0,
            h_mean: 0.1,
            ..Pair::default()
        };
        assert!(e.dp(&pair(0.0, 0.0, -0.15)) > 0.0);
        let down = e.dp(&pair(2.0, 1.0, 0.0));
        let up = e.dp(&pair(1.0, 2.0, 0.0));
        assert!(down < 0.0 && (down + up).abs() < 1e-12, "{down} {up}");
    }

    #[test]
    fn diffusivity_is_alpha_c_h_over_8() {
        let e = Edac {
            alpha: 0.5,
            c0: 16.0,
        };
        assert!((e.diffusivity(0.1) - 0.1).abs() < 1e-15);
    }
}
