//! Physics terms, one file each, and the registry that picks those a scene needs.
//!
//! The pair loop in `forces.rs` composes the terms listed in [`Terms`]; a term the case does not
//! enable is `None` and costs one predictable branch per pair, nothing per particle.

pub mod cleary1998_viscosity;
pub mod ideal_gas;
pub mod monaghan1992_viscosity;
pub mod monaghan1997_viscosity;
pub mod price2008_conductivity;

pub use cleary1998_viscosity::Cleary1998;
pub use ideal_gas::IdealGas;
pub use monaghan1992_viscosity::Monaghan1992;
pub use monaghan1997_viscosity::Monaghan1997;
pub use price2008_conductivity::Price2008;

/// What the viscosity and conductivity terms need to know about a pair `a`, `b`.
#[derive(Debug, Clone, Copy)]
pub struct PairState {
    /// `v_ab · r_ab`.
    pub vr: f64,
    /// `|r_ab|²`.
    pub r2: f64,
    pub h_a: f64,
    pub h_b: f64,
    pub h_mean: f64,
    pub rho_a: f64,
    pub rho_b: f64,
    pub rho_mean: f64,
    pub c_a: f64,
    pub c_b: f64,
    pub c_mean: f64,
    pub p_a: f64,
    pub p_b: f64,
    pub u_a: f64,
    pub u_b: f64,
}

/// Artificial viscosity schemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viscosity {
    Monaghan1992(Monaghan1992),
    Cleary1998(Cleary1998),
    Monaghan1997(Monaghan1997),
}

impl Viscosity {
    #[inline]
    pub fn pi(&self, s: &PairState) -> f64 {
        match self {
            Viscosity::Monaghan1992(v) => v.pi(s),
            Viscosity::Cleary1998(v) => v.pi(s),
            Viscosity::Monaghan1997(v) => v.pi(s),
        }
    }
}

/// The terms a scene enables, built once from its configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms<const D: usize> {
    pub eos: IdealGas,
    pub viscosity: Option<Viscosity>,
    pub conductivity: Option<Price2008>,
    /// Uniform body acceleration; potential energy `−Σ m g·x`.
    pub gravity: Option<crate::particles::Vector<D>>,
}
