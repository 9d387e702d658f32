//! The terms of one evaluation of the pair loop: the list of its rate fields, each enabled
//! term bound to the per-particle state it reads ([`LoopTerms`]), and the hooks at which the
//! loop calls the terms that are on for a particle ([`On`]), in the order of the contract of
//! `forces/mod.rs`. A new term of the pair loop is registered here.

use crate::lane::Lane;

use super::pair::{Own, Pair, PairLanes};
use super::rates::rate_fields;
use super::term::{PairTerm, PiTerm};
use crate::kernel::Kernel;
use crate::particles::{cut, Particles};
use crate::physics::{
    ConductivitySwitchLoop, DeltaSph, EdacLoop, Morris1997Loop, Price2008, Terms, TransportLoop,
    Viscosity, ViscositySwitchLoop, WallSlip, XsphLoop,
};
use crate::vector::Vector;

rate_fields! {
    /// dv/dt.
    a: Vector<D> = Vector::zeros(), in |p| Some(&mut p.a);
    /// du/dt (energy equation only).
    du: f64 = 0.0, in |p| Some(&mut p.du);
    /// dρ/dt (continuity density only).
    drho: f64 = 0.0, in |p| Some(&mut p.drho);
    /// The fastest signal velocity of the particle's pairs (for the CFL limit).
    v_sig: f64 = 0.0, in |p| Some(&mut p.v_sig);
    /// Partners within the particle's own support, itself included.
    neighbours: u32 = 0, in |p| Some(&mut p.neighbours);
    /// The terms' own rates, stored into their states.
    xsph: Vector<D> = Vector::zeros(),
        in |p| p.states.xsph.as_mut().map(|s| &mut s.correction);
    dalpha: f64 = 0.0,
        in |p| p.states.viscosity_switch.as_mut().map(|s| &mut s.dalpha);
    dalpha_u: f64 = 0.0,
        in |p| p.states.conductivity_switch.as_mut().map(|s| &mut s.dalpha);
    a_transport: Vector<D> = Vector::zeros(),
        in |p| p.states.transport.as_mut().map(|s| &mut s.acceleration);
    dp: f64 = 0.0, in |p| p.states.edac.as_mut().map(|s| &mut s.dp);
}

/// Whether δ-SPH is the only one of the rarer terms the scene enables: the plain loop's
/// lanes (`packed.rs`) then carry it.
pub(super) fn extra_is_delta_only(terms: &Terms) -> bool {
    terms.delta_sph.is_some()
        && !has_extra(&Terms {
            delta_sph: None,
            ..*terms
        })
}

/// Whether the scene enables one of the rarer terms (the `EXTRA` group of `forces/mod.rs`).
pub(super) fn has_extra(terms: &Terms) -> bool {
    terms.viscosity_switch.is_some()
        || terms.conductivity.is_some()
        || terms.conductivity_switch.is_some()
        || terms.physical_viscosity.is_some()
        || terms.delta_sph.is_some()
        || terms.xsph.is_some()
        || terms.transport.is_some()
}

/// The enabled terms of one evaluation, bound to the per-particle states they read.
pub(super) struct LoopTerms<'a, const D: usize> {
    viscosity: Option<Viscosity>,
    viscosity_switch: Option<ViscositySwitchLoop<'a>>,
    conductivity: Option<Price2008>,
    conductivity_switch: Option<ConductivitySwitchLoop<'a>>,
    physical_viscosity: Option<Morris1997Loop<'a, D>>,
    delta_sph: Option<DeltaSph>,
    xsph: Option<XsphLoop>,
    transport: Option<TransportLoop<'a, D>>,
    edac: Option<EdacLoop<'a>>,
    gravity: Option<Vector<D>>,
    /// Whether the artificial viscosity acts between fluid and wall (not with free slip).
    wall_viscosity: bool,
}

impl<'a, const D: usize> LoopTerms<'a, D> {
    /// The terms `terms` enables, bound to the states in `p`; `unit` is EDAC's `1/(Ω ρ²)`.
    pub(super) fn of(terms: &Terms, p: &'a Particles<D>, kernel: Kernel, unit: &'a [f64]) -> Self {
        let s = &p.states;
        let no_slip = terms.wall_slip == WallSlip::NoSlip;
        LoopTerms {
            viscosity: terms.viscosity,
            viscosity_switch: terms
                .viscosity_switch
                .zip(s.viscosity_switch.as_ref())
                .map(|(t, s)| t.in_loop(s)),
            conductivity: terms.conductivity,
            conductivity_switch: terms
                .conductivity_switch
                .zip(s.conductivity_switch.as_ref())
                .map(|(t, s)| t.in_loop(s)),
            physical_viscosity: terms
                .physical_viscosity
                .map(|t| t.in_loop(no_slip, &p.v_wall, p.n_real)),
            delta_sph: terms.delta_sph,
            xsph: terms.xsph.map(|_| XsphLoop { kernel }),
            transport: terms
                .transport
                .zip(s.transport.as_ref())
                .map(|(t, s)| t.in_loop(s)),
            edac: terms.edac.map(|t| t.in_loop(unit)),
            gravity: terms.gravity.map(|g| g.vector::<D>()),
            wall_viscosity: no_slip,
        }
    }
}

impl<const D: usize> LoopTerms<'_, D> {
    /// The plain loop's hook before the pressure (`packed.rs`), four pairs at once: what
    /// [`On::before_pressure`] returns when neither the switches nor the conductivity are on,
    /// `Π_ab` of the viscosity, and 0 for the lanes of `walls` with free slip.
    #[inline(always)]
    pub(super) fn pi_lanes<L: Lane>(&self, pairs: &PairLanes<L>, walls: L) -> L {
        let pi = match &self.viscosity {
            Some(visc) => visc.pi_lanes(pairs),
            None => L::ZERO,
        };
        if self.wall_viscosity {
            pi
        } else {
            walls.blend(L::ZERO, pi)
        }
    }

    /// δ-SPH's contributions to `dρ` of four pairs (`None` when it is off), to be added after
    /// the continuity equation's, as [`On::after_pressure`] adds them; the wall partners'
    /// lanes are the caller's to skip.
    #[inline(always)]
    pub(super) fn delta_lanes<L: Lane>(&self, pairs: &PairLanes<L>) -> Option<L> {
        self.delta_sph.map(|t| t.drho_lanes(pairs))
    }
}

/// A term that is on for particle a (copied out of [`LoopTerms`], so that the pair loop reads
/// its coefficients from registers), with its sums over a's pairs.
type Started<T, const D: usize> = Option<(T, <T as PairTerm<D>>::Sums)>;

/// A term that is on (enabled, and its group `on`), with its sums over particle a's pairs.
#[inline(always)]
fn started<T: PairTerm<D> + Copy, const D: usize>(
    term: Option<&T>,
    on: bool,
    a: &Own<D>,
) -> Started<T, D> {
    term.filter(|_| on).map(|t| (*t, t.start(a)))
}

/// The terms that are on for one particle a, with their sums over its pairs.
pub(super) struct On<'a, const D: usize> {
    viscosity: Option<Viscosity>,
    viscosity_switch: Started<ViscositySwitchLoop<'a>, D>,
    conductivity: Started<Price2008, D>,
    conductivity_switch: Started<ConductivitySwitchLoop<'a>, D>,
    edac: Started<EdacLoop<'a>, D>,
    physical_viscosity: Started<Morris1997Loop<'a, D>, D>,
    delta_sph: Started<DeltaSph, D>,
    xsph: Started<XsphLoop, D>,
    transport: Started<TransportLoop<'a, D>, D>,
    wall_viscosity: bool,
}

impl<'a, const D: usize> LoopTerms<'a, D> {
    /// The terms on for particle a: `EDAC`'s group and the `EXTRA` group are compiled in.
    #[inline(always)]
    pub(super) fn start<const EDAC: bool, const EXTRA: bool>(&self, a: &Own<D>) -> On<'a, D> {
        On {
            viscosity: self.viscosity,
            viscosity_switch: started(self.viscosity_switch.as_ref(), EXTRA, a),
            conductivity: started(self.conductivity.as_ref(), EXTRA, a),
            conductivity_switch: started(self.conductivity_switch.as_ref(), EXTRA, a),
            edac: started(self.edac.as_ref(), EDAC, a),
            physical_viscosity: started(self.physical_viscosity.as_ref(), EXTRA, a),
            delta_sph: started(self.delta_sph.as_ref(), EXTRA, a),
            xsph: started(self.xsph.as_ref(), EXTRA, a),
            transport: started(self.transport.as_ref(), EXTRA, a),
            wall_viscosity: self.wall_viscosity,
        }
    }
}

impl<const D: usize> On<'_, D> {
    /// A partner within a's own support, a included; `p_b` its pressure.
    #[inline(always)]
    pub(super) fn neighbour(&mut self, p_b: f64) {
        if let Some((t, s)) = &mut self.edac {
            t.neighbour(s, p_b);
        }
    }

    /// The hooks before the pressure term: the switches' pair coefficients, the conductivity
    /// (into `du`, before the energy equation), and `Π_ab` of the viscosity, returned.
    #[inline(always)]
    pub(super) fn before_pressure(&mut self, pair: &Pair<D>, r: &mut Rates<D>) -> f64 {
        let alpha_ab = self.viscosity_switch.as_mut().map(|(t, s)| t.pair(s, pair));
        if let Some((cond, s)) = &mut self.conductivity {
            let cond = match &mut self.conductivity_switch {
                Some((sw, sums)) => cond.with_alpha_u(sw.pair(sums, pair)),
                None => *cond,
            };
            r.du += cond.pair(s, pair);
        }
        // Free slip: no viscous stress from the walls, the artificial viscosity's included (it
        // acted as a floor friction that slowed a dam break's thin front). The flag first: with
        // no slip (the default) b's kind is then not needed here.
        if !self.wall_viscosity && pair.b_is_wall {
            return 0.0;
        }
        match (&self.viscosity, alpha_ab) {
            (Some(visc), Some(alpha)) => visc.with_alpha(alpha).pi(pair),
            (Some(visc), None) => visc.pi(pair),
            (None, _) => 0.0,
        }
    }

    /// The hooks after the pressure, energy and continuity terms: EDAC, the physical viscosity
    /// (into `a`), δ-SPH (into `dρ`), XSPH and the transport velocity (into `a`).
    #[inline(always)]
    pub(super) fn after_pressure(&mut self, pair: &Pair<D>, r: &mut Rates<D>) {
        if let Some((t, s)) = &mut self.edac {
            t.pair(s, pair);
        }
        if let Some(acc) = self
            .physical_viscosity
            .as_mut()
            .and_then(|(t, s)| t.pair(s, pair))
        {
            r.a += acc;
        }
        if let Some(drho) = self.delta_sph.as_mut().and_then(|(t, s)| t.pair(s, pair)) {
            r.drho += drho;
        }
        if let Some((t, s)) = &mut self.xsph {
            t.pair(s, pair);
        }
        if let Some((t, s)) = &mut self.transport {
            r.a += t.pair(s, pair);
        }
    }

    /// After a's pairs: EDAC's mean pressure, then gravity, into `a`; the terms' own rates.
    #[inline(always)]
    pub(super) fn finish(self, terms: &LoopTerms<'_, D>, a: &Own<D>, r: &mut Rates<D>) {
        if let Some((t, s)) = self.edac {
            let (mean_pressure, dp) = t.finish(s, a);
            if let Some(acc) = mean_pressure {
                r.a += acc;
            }
            r.dp = dp;
        }
        if let Some(g) = terms.gravity {
            r.a += g;
        }
        if let Some((t, s)) = self.viscosity_switch {
            r.dalpha = t.finish(s, a);
        }
        if let Some((t, s)) = self.conductivity_switch {
            r.dalpha_u = t.finish(s, a);
        }
        if let Some((t, s)) = self.xsph {
            r.xsph = t.finish(s, a);
        }
        if let Some((t, s)) = self.transport {
            r.a_transport = t.finish(s, a);
        }
    }
}
