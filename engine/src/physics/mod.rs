//! Physics terms, one file each, and the registry that picks those a scene needs.
//!
//! The pair loop in `forces.rs` composes the terms listed in [`Terms`]; a term the case does not
//! enable is `None` and costs one predictable branch per pair, nothing per particle.

pub mod adami2012_wall;
pub mod adami2013_transport;
pub mod cleary1998_viscosity;
pub mod gravity;
pub mod ideal_gas;
pub mod molteni2009_delta;
pub mod monaghan1992_viscosity;
pub mod monaghan1997_viscosity;
pub mod morris1997_viscosity;
pub mod morris_monaghan1997_switch;
pub mod price2008_conductivity;
pub mod price2008_conductivity_switch;
pub mod ramachandran2019_edac;
pub mod tait;

pub use adami2012_wall::WallSlip;
pub use adami2013_transport::TransportVelocity;
pub use cleary1998_viscosity::Cleary1998;
pub use gravity::Gravity;
pub use ideal_gas::IdealGas;
pub use molteni2009_delta::DeltaSph;
pub use monaghan1992_viscosity::Monaghan1992;
pub use monaghan1997_viscosity::Monaghan1997;
pub use morris1997_viscosity::Morris1997;
pub use morris_monaghan1997_switch::MorrisMonaghan1997;
pub use price2008_conductivity::Price2008;
pub use price2008_conductivity_switch::Price2008Switch;
pub use ramachandran2019_edac::Edac;
pub use tait::Tait;

/// The equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Eos {
    IdealGas(IdealGas),
    Tait(Tait),
}

impl Eos {
    /// An ideal gas evolves its internal energy; a Tait liquid has none to evolve.
    pub fn has_energy_equation(&self) -> bool {
        matches!(self, Eos::IdealGas(_))
    }

    /// (P, c) from density and (for a gas) specific internal energy.
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, u: f64) -> (f64, f64) {
        match self {
            Eos::IdealGas(g) => g.pressure_and_sound_speed(rho, u),
            Eos::Tait(t) => t.pressure_and_sound_speed(rho),
        }
    }
}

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

    /// Whether the scheme has a linear coefficient α that a switch may set per pair.
    pub fn takes_switch(&self) -> bool {
        matches!(
            self,
            Viscosity::Monaghan1992(_) | Viscosity::Monaghan1997(_)
        )
    }

    /// The same scheme with its linear coefficient α replaced (a viscosity switch's `ᾱ_ab`).
    #[inline]
    pub fn with_alpha(&self, alpha: f64) -> Viscosity {
        match *self {
            Viscosity::Monaghan1992(v) => Viscosity::Monaghan1992(Monaghan1992 { alpha, ..v }),
            Viscosity::Monaghan1997(v) => Viscosity::Monaghan1997(Monaghan1997 { alpha, ..v }),
            other => other,
        }
    }
}

/// The terms a scene enables, independent of the dimension. The combinations a case may not
/// ask for are refused by the case's validation (`proto/src/validate.rs`), at their JSON
/// pointers; the engine does not check them again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    pub eos: Eos,
    pub viscosity: Option<Viscosity>,
    /// Per-particle viscosity coefficients α (only with a viscosity that has an α: Monaghan
    /// 1992 or 1997).
    pub viscosity_switch: Option<MorrisMonaghan1997>,
    pub conductivity: Option<Price2008>,
    /// Per-particle conductivity coefficients α_u (only with a conductivity).
    pub conductivity_switch: Option<Price2008Switch>,
    /// Uniform body acceleration; potential energy `−Σ m g·x`.
    pub gravity: Option<Gravity>,
    /// Laminar viscosity.
    pub physical_viscosity: Option<Morris1997>,
    /// δ-SPH density diffusion (continuity density only), with the Tait c0 it diffuses at.
    pub delta_sph: Option<DeltaSph>,
    /// How wall particles act on the fluid's viscous terms.
    pub wall_slip: WallSlip,
    /// XSPH velocity smoothing ε (Monaghan 1989): particles drift with
    /// `v_a + ε Σ_b m_b/ρ̄_ab (v_b − v_a) W_ab`.
    pub xsph: Option<f64>,
    /// Transport-velocity formulation (Adami et al. 2013): particles drift with
    /// `v_a + Δt/2 â_a`, and the momentum equation gains the stress of that correction.
    pub transport: Option<TransportVelocity>,
    /// EDAC (Ramachandran & Puri 2019): the pressure is evolved by its own equation instead of
    /// following the density through the EOS (which then gives only ρ0 and c0), and the
    /// pressure gradient takes out each particle's neighbourhood mean.
    pub edac: Option<Edac>,
}
