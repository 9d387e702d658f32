//! Physics terms, one file each, and the registries of those a scene enables ([`Terms`]) and
//! of their per-particle states ([`TermStates`]).
//!
//! Each term of the pair loop implements `forces::term::PairTerm` (or, an artificial
//! viscosity, `PiTerm`) in its own file; the pair loop in `forces/mod.rs` calls the terms
//! listed in [`Terms`] at fixed hooks. A term the case does not enable is `None`: it is never
//! called, and its state is never allocated.

pub mod adami2012_wall;
pub mod adami2013_transport;
pub mod cleary1998_viscosity;
pub mod gravity;
pub mod ideal_gas;
pub mod molteni2009_delta;
pub mod monaghan1989_xsph;
pub mod monaghan1992_viscosity;
pub mod monaghan1997_viscosity;
pub mod morris1997_viscosity;
pub mod morris_monaghan1997_switch;
pub mod price2008_conductivity;
pub mod price2008_conductivity_switch;
pub mod ramachandran2019_edac;
pub mod state;
pub mod switch_state;
pub mod tait;

use crate::lane::Lane;

use crate::forces::pair::{Pair, PairLanes};
use crate::forces::term::PiTerm;
use crate::vector::Vector;
use state::{Rated, TermState};

pub use adami2012_wall::WallSlip;
pub use adami2013_transport::{TransportLoop, TransportState, TransportVelocity};
pub use cleary1998_viscosity::Cleary1998;
pub use gravity::Gravity;
pub use ideal_gas::IdealGas;
pub use molteni2009_delta::DeltaSph;
pub use monaghan1989_xsph::{XsphLoop, XsphState};
pub use monaghan1992_viscosity::Monaghan1992;
pub use monaghan1997_viscosity::Monaghan1997;
pub use morris1997_viscosity::{Morris1997, Morris1997Loop};
pub use morris_monaghan1997_switch::{MorrisMonaghan1997, ViscositySwitchLoop};
pub use price2008_conductivity::Price2008;
pub use price2008_conductivity_switch::{ConductivitySwitchLoop, Price2008Switch};
pub use ramachandran2019_edac::{Edac, EdacLoop, EdacState};
pub use switch_state::SwitchState;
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

/// Artificial viscosity schemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viscosity {
    Monaghan1992(Monaghan1992),
    Cleary1998(Cleary1998),
    Monaghan1997(Monaghan1997),
}

impl PiTerm for Viscosity {
    #[inline(always)]
    fn pi<const D: usize>(&self, s: &Pair<D>) -> f64 {
        match self {
            Viscosity::Monaghan1992(v) => v.pi(s),
            Viscosity::Cleary1998(v) => v.pi(s),
            Viscosity::Monaghan1997(v) => v.pi(s),
        }
    }

    #[inline(always)]
    fn pi_lanes<L: Lane>(&self, s: &PairLanes<L>) -> L {
        match self {
            Viscosity::Monaghan1992(v) => v.pi_lanes(s),
            Viscosity::Cleary1998(v) => v.pi_lanes(s),
            Viscosity::Monaghan1997(v) => v.pi_lanes(s),
        }
    }
}

impl Viscosity {
    /// Whether the scheme has a linear coefficient α that a switch may set per pair.
    pub fn takes_switch(&self) -> bool {
        matches!(
            self,
            Viscosity::Monaghan1992(_) | Viscosity::Monaghan1997(_)
        )
    }

    /// The same scheme with its linear coefficient α replaced (a viscosity switch's `ᾱ_ab`).
    #[inline(always)]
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

impl Terms {
    /// Whether the pair loop reads the walls' no-slip velocity ṽ (Adami 2012): only the
    /// physical viscosity with no-slip walls does, so it is computed and kept only then.
    pub fn uses_wall_velocity(&self) -> bool {
        self.physical_viscosity.is_some() && self.wall_slip == WallSlip::NoSlip
    }
}

/// The per-particle states of the enabled terms, each allocated by its term (`None` when the
/// term is off), and carried by [`crate::Particles`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TermStates<const D: usize> {
    /// α of every particle (the viscosity switch).
    pub viscosity_switch: Option<SwitchState>,
    /// α_u of every particle (the conductivity switch).
    pub conductivity_switch: Option<SwitchState>,
    /// The XSPH correction of each fluid particle.
    pub xsph: Option<XsphState<D>>,
    /// The transport velocity's â and shift of each fluid particle.
    pub transport: Option<TransportState<D>>,
    /// EDAC's dp/dt of each fluid particle.
    pub edac: Option<EdacState>,
}

/// Runs `$body` with `$s` bound to each state that is allocated, in the order of the fields
/// (which is the order of the drift corrections).
macro_rules! each_state {
    (&mut $states:expr, $s:ident => $body:expr) => {{
        let states = &mut $states;
        if let Some($s) = &mut states.viscosity_switch {
            $body;
        }
        if let Some($s) = &mut states.conductivity_switch {
            $body;
        }
        if let Some($s) = &mut states.xsph {
            $body;
        }
        if let Some($s) = &mut states.transport {
            $body;
        }
        if let Some($s) = &mut states.edac {
            $body;
        }
    }};
    (&$states:expr, $s:ident => $body:expr) => {{
        let states = &$states;
        if let Some($s) = &states.viscosity_switch {
            $body;
        }
        if let Some($s) = &states.conductivity_switch {
            $body;
        }
        if let Some($s) = &states.xsph {
            $body;
        }
        if let Some($s) = &states.transport {
            $body;
        }
        if let Some($s) = &states.edac {
            $body;
        }
    }};
}

impl<const D: usize> TermStates<D> {
    /// The states of the terms `terms` enables, for `n` fluid particles of `total` (fluid and
    /// walls).
    pub fn new(terms: &Terms, n: usize, total: usize) -> Self {
        TermStates {
            viscosity_switch: terms.viscosity_switch.map(|s| s.allocate(n, total)),
            conductivity_switch: terms.conductivity_switch.map(|s| s.allocate(n, total)),
            xsph: terms.xsph.map(|epsilon| XsphState::new(epsilon, n)),
            transport: terms.transport.map(|t| t.allocate(n)),
            edac: terms.edac.map(|e| e.allocate(n)),
        }
    }

    /// [`TermState::remove_ghosts`] of every state.
    pub fn remove_ghosts(&mut self, n_persistent: usize) {
        each_state!(&mut *self, s => TermState::<D>::remove_ghosts(s, n_persistent));
    }

    /// [`TermState::push_ghost`] of every state.
    pub fn push_ghost(&mut self, of: usize) {
        each_state!(&mut *self, s => TermState::<D>::push_ghost(s, of));
    }

    /// [`TermState::refresh_ghosts`] of every state.
    pub fn refresh_ghosts(&mut self, first: usize, ghost_of: &[u32]) {
        each_state!(&mut *self, s => TermState::<D>::refresh_ghosts(s, first, ghost_of));
    }

    /// Appends the values every state advances by a rate; `pressure` is the particles'
    /// pressure, for EDAC's.
    pub fn rated<'a>(&'a mut self, pressure: &'a mut [f64], out: &mut Vec<Rated<'a>>) {
        let mut pressure = Some(pressure);
        each_state!(&mut *self, s => out.extend(TermState::<D>::rated(s, &mut pressure)));
    }

    /// [`TermState::before_drift`] of every state.
    pub fn before_drift(&mut self, dt_step: f64) {
        each_state!(&mut *self, s => TermState::<D>::before_drift(s, dt_step));
    }

    /// Fluid particle `i`'s drift velocity `v` with every state's correction.
    #[inline(always)]
    pub fn correct_drift(&self, i: usize, v: &mut Vector<D>) {
        each_state!(&*self, s => TermState::<D>::correct_drift(s, i, v));
    }

    /// Whether a state corrects the drift velocity ([`Self::correct_drift`] is not the
    /// identity): XSPH and the transport velocity.
    pub fn corrects_drift(&self) -> bool {
        self.xsph.is_some() || self.transport.is_some()
    }

    /// Bytes held (capacity), for memory reports.
    pub fn bytes(&self) -> usize {
        let mut bytes = 0;
        each_state!(&*self, s => bytes += TermState::<D>::bytes(s));
        bytes
    }
}
