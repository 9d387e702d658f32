//! The reference a case declares, one room per reference. Each room builds its measurement from
//! the case once per run and gives the error norms of a run against it ([`Reference`]): what
//! `sph run` prints, `sph study` compares and `sph plot` draws. [`CaseReference`] is the list of
//! the rooms; [`RunReference`] follows a run, sampling the output frames of references judged
//! on a run's history. [`panels`] makes each reference's comparison panels as data, for
//! `sph plot` and the dashboard.

pub mod channel_flow;
pub mod dam_break;
pub mod hydrostatic;
pub mod kelvin_helmholtz;
pub mod lid_driven_cavity;
pub mod noh;
pub mod panels;
pub mod sedov;
pub mod shock_tube;
pub mod taylor_green;

pub use channel_flow::{ChannelSlabs, ChannelSpec};
pub use hydrostatic::{HydrostaticSlabs, HYDROSTATIC_SLABS};
pub use sedov::SedovShells;

use sph_engine::reference::dam_break::DamBreak;
use sph_engine::reference::ghia::LidDrivenCavity;
use sph_engine::reference::{KelvinHelmholtz, Noh, ShockTube, TaylorGreen};
use sph_engine::Frame;
use sph_proto as proto;

/// Named error norms, the primary one first.
pub type Norms = Vec<(&'static str, f64)>;

/// A reference solution as a run is measured against it. A new reference implements this in
/// its room, `runner/src/reference/<name>.rs`, and adds its variant to [`CaseReference`] with
/// its arms in [`CaseReference::from_case`] and [`each_reference!`](crate::each_reference).
/// The methods are named apart from the engine's own `errors` and `sample`, which the rooms
/// implement them with (an inherent method would win a call by the same name).
pub trait Reference: Sized {
    /// What the case declares of it (its entry of [`proto::Reference`]).
    type Spec;
    /// Built from the case, in the geometry of its fluid. `Ok(None)` when the case lacks what
    /// the reference needs (a Tait EOS for the hydrostatic tank, a Morris viscosity for the
    /// channel flows, gravity for the liquids under it, a fluid block): the run is then not
    /// measured. `Err` when the declared solution cannot be had: the run fails.
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String>;
    /// The reference's name, as a case declares it.
    fn name(&self) -> &'static str;
    /// The norms of `frame` (the final one); `None` when the frame cannot be measured.
    fn norms(&self, frame: &Frame) -> Option<Norms>;
    /// What it measures on every output frame, when it judges a run by its history; `None`
    /// (the default) for a reference judged on the final frame alone.
    fn history_sample(&self, _frame: &Frame) -> Option<f64> {
        None
    }
    /// The norms of a run from its final frame and the `(t, sample)` history of its output
    /// frames ([`Reference::history_sample`]). Default: the final frame's.
    fn norms_of_run(&self, frame: &Frame, _history: &[(f64, f64)]) -> Option<Norms> {
        self.norms(frame)
    }
}

/// Named error norms of a run or a frame; `errors[0]` is the primary one.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceReport {
    pub reference: &'static str,
    pub errors: Norms,
}

/// A case's reference, built: one variant per room.
#[derive(Debug, Clone)]
pub enum CaseReference {
    ShockTube(ShockTube),
    Hydrostatic(HydrostaticSlabs),
    /// Poiseuille or Couette.
    ChannelFlow(ChannelSlabs),
    DamBreak(DamBreak),
    TaylorGreen(TaylorGreen),
    LidDrivenCavity(LidDrivenCavity),
    Sedov(SedovShells),
    Noh(Noh),
    /// Judged on the history of the seeded mode's amplitude, not on the final frame alone.
    KelvinHelmholtz(KelvinHelmholtz),
}

/// `$body` with `$r` bound to the reference inside a [`CaseReference`], whichever it is: the one
/// list of the references, which [`panels`](crate::reference::panels) walks too (so each must have its comparison).
#[macro_export]
macro_rules! each_reference {
    ($reference:expr, $r:ident => $body:expr) => {
        match $reference {
            $crate::reference::CaseReference::ShockTube($r) => $body,
            $crate::reference::CaseReference::Hydrostatic($r) => $body,
            $crate::reference::CaseReference::ChannelFlow($r) => $body,
            $crate::reference::CaseReference::DamBreak($r) => $body,
            $crate::reference::CaseReference::TaylorGreen($r) => $body,
            $crate::reference::CaseReference::LidDrivenCavity($r) => $body,
            $crate::reference::CaseReference::Sedov($r) => $body,
            $crate::reference::CaseReference::Noh($r) => $body,
            $crate::reference::CaseReference::KelvinHelmholtz($r) => $body,
        }
    };
}

impl CaseReference {
    /// The reference `case` declares, built once ([`Reference::from_case`]); `Ok(None)` when
    /// it declares none or lacks what the reference needs.
    pub fn from_case(case: &proto::Case) -> Result<Option<Self>, String> {
        fn room<R: Reference>(
            case: &proto::Case,
            spec: &R::Spec,
            variant: fn(R) -> CaseReference,
        ) -> Result<Option<CaseReference>, String> {
            Ok(R::from_case(case, spec)?.map(variant))
        }
        use proto::Reference as Declared;
        let Some(declared) = &case.reference else {
            return Ok(None);
        };
        match declared {
            Declared::ShockTube(s) => room(case, s, Self::ShockTube),
            Declared::Hydrostatic(s) => room(case, s, Self::Hydrostatic),
            Declared::Poiseuille(s) => room(case, &ChannelSpec::from(s), Self::ChannelFlow),
            Declared::Couette(s) => room(case, &ChannelSpec::from(s), Self::ChannelFlow),
            Declared::DamBreak(s) => room(case, s, Self::DamBreak),
            Declared::TaylorGreen(s) => room(case, s, Self::TaylorGreen),
            Declared::LidDrivenCavity(s) => room(case, s, Self::LidDrivenCavity),
            Declared::Sedov(s) => room(case, s, Self::Sedov),
            Declared::Noh(s) => room(case, s, Self::Noh),
            Declared::KelvinHelmholtz(s) => room(case, s, Self::KelvinHelmholtz),
        }
    }

    /// The reference's name, as a case declares it.
    pub fn name(&self) -> &'static str {
        crate::each_reference!(self, r => r.name())
    }

    /// [`Reference::history_sample`].
    pub fn sample(&self, frame: &Frame) -> Option<f64> {
        crate::each_reference!(self, r => r.history_sample(frame))
    }

    /// The errors of `frame` (the final one) against the reference; `None` when the frame
    /// cannot be measured (a dam break without fluid on the floor, a cavity without a table at
    /// its Reynolds number, a reference judged on the history: [`CaseReference::errors_of_run`]).
    pub fn errors(&self, frame: &Frame) -> Option<ReferenceReport> {
        self.report(crate::each_reference!(self, r => r.norms(frame))?)
    }

    /// The errors of a run from its final frame and the `(t, sample)` history of its output
    /// frames ([`CaseReference::sample`]); `None` when it cannot be measured.
    pub fn errors_of_run(&self, frame: &Frame, history: &[(f64, f64)]) -> Option<ReferenceReport> {
        self.report(crate::each_reference!(self, r => r.norms_of_run(frame, history))?)
    }

    /// The shock tube, when that is the reference (its full errors, with the shock position,
    /// are [`crate::RunSummary::shock_tube`]).
    pub fn shock_tube(&self) -> Option<&ShockTube> {
        match self {
            Self::ShockTube(tube) => Some(tube),
            _ => None,
        }
    }

    fn report(&self, errors: Norms) -> Option<ReferenceReport> {
        Some(ReferenceReport {
            reference: self.name(),
            errors,
        })
    }
}

/// The reference `case` declares, built ([`CaseReference::from_case`]), or `None` when there is
/// none to measure against — also when it cannot be had, which fails a run but not a plot.
pub fn case_reference(case: &proto::Case) -> Option<CaseReference> {
    CaseReference::from_case(case).ok().flatten()
}

/// The errors of `frame` (the final one) against `case`'s reference, if it declares one.
pub fn reference_errors(case: &proto::Case, frame: &Frame) -> Option<ReferenceReport> {
    case_reference(case)?.errors(frame)
}

/// The errors of a run's output `frames` (in time order) against `case`'s reference.
pub fn reference_errors_over(case: &proto::Case, frames: &[Frame<'_>]) -> Option<ReferenceReport> {
    let mut run = RunReference::new(case_reference(case));
    frames.iter().for_each(|f| run.observe(f));
    run.report(frames.last()?)
}

/// A case's reference following a run: samples every output frame, reports at the end.
#[derive(Debug, Clone)]
pub struct RunReference {
    reference: Option<CaseReference>,
    history: Vec<(f64, f64)>,
}

impl RunReference {
    /// Follows a run against `reference` (built once, by the run).
    pub fn new(reference: Option<CaseReference>) -> Self {
        Self {
            reference,
            history: Vec::new(),
        }
    }

    /// The reference followed.
    pub fn reference(&self) -> Option<&CaseReference> {
        self.reference.as_ref()
    }

    /// Takes an output frame.
    pub fn observe(&mut self, frame: &Frame) {
        if let Some(s) = self.reference.as_ref().and_then(|r| r.sample(frame)) {
            self.history.push((frame.t, s));
        }
    }

    /// Restores the history of a run resumed from a checkpoint.
    pub fn set_history(&mut self, history: Vec<(f64, f64)>) {
        self.history = history;
    }

    /// The `(t, sample)` history so far.
    pub fn history(&self) -> &[(f64, f64)] {
        &self.history
    }

    /// The errors of the run whose final frame is `frame`.
    pub fn report(&self, frame: &Frame) -> Option<ReferenceReport> {
        self.reference.as_ref()?.errors_of_run(frame, &self.history)
    }

    /// The reference, for the run's summary.
    pub fn into_reference(self) -> Option<CaseReference> {
        self.reference
    }
}

/// The `axis` extent of the case's fluid blocks, `None` without fluid.
fn fluid_extent(case: &proto::Case, axis: usize) -> Option<(f64, f64)> {
    let fluid = case
        .blocks
        .iter()
        .filter(|b| b.kind == proto::BlockKindSpec::Fluid);
    let (lo, hi) = fluid.fold((f64::MAX, f64::MIN), |(l, h), b| {
        (l.min(b.min[axis]), h.max(b.max[axis]))
    });
    (lo < hi).then_some((lo, hi))
}

/// The spacing of the first fluid block.
fn fluid_spacing(case: &proto::Case) -> Option<f64> {
    case.blocks
        .iter()
        .find(|b| b.kind == proto::BlockKindSpec::Fluid)
        .map(|b| b.spacing)
}

/// The magnitude of the case's gravity, if it has one.
fn gravity(case: &proto::Case) -> Option<f64> {
    case.physics
        .gravity
        .as_ref()
        .map(|g| g.iter().map(|c| c * c).sum::<f64>().sqrt())
}

/// The ratio of specific heats of the case's ideal gas, if its gas is ideal.
fn ideal_gas_gamma(case: &proto::Case) -> Option<f64> {
    match case.physics.eos {
        proto::EosSpec::IdealGas { gamma } => Some(gamma),
        _ => None,
    }
}

/// `x` padded with zeros to three entries.
fn padded(x: &[f64]) -> [f64; 3] {
    let mut p = [0.0; 3];
    p[..x.len()].copy_from_slice(x);
    p
}
