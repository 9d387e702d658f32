//! [`AnySimulation`]: a simulation of any dimension, which dispatches once on the dimension to
//! one of the three compiled engines, and the [`Frame`]s it gives of its particles.

use std::borrow::Cow;

use super::frame::{or_zeros, owned_padded, padded, Frame};
use super::Scene;
use crate::cancel::Cancel;
use crate::config::DensityMethod;
use crate::diagnostics::{pad, Diagnostics};
use crate::error::EngineError;
use crate::simulation::Simulation;

/// A simulation of any dimension.
#[derive(Debug, Clone)]
pub enum AnySimulation {
    D1(Simulation<1>),
    D2(Simulation<2>),
    D3(Simulation<3>),
}

macro_rules! each {
    ($self:expr, $s:ident => $body:expr) => {
        match $self {
            AnySimulation::D1($s) => $body,
            AnySimulation::D2($s) => $body,
            AnySimulation::D3($s) => $body,
        }
    };
}

impl AnySimulation {
    pub fn new(scene: &Scene) -> Result<Self, EngineError> {
        Self::new_cancellable(scene, Cancel::NEVER)
    }

    /// [`Self::new`], polling `cancel` throughout the set-up ([`Simulation::new_cancellable`]).
    pub fn new_cancellable(scene: &Scene, cancel: Cancel<'_>) -> Result<Self, EngineError> {
        Ok(match scene.dimension {
            1 => AnySimulation::D1(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            2 => AnySimulation::D2(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            3 => AnySimulation::D3(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            d => return Err(EngineError::InvalidScene(format!("dimension {d}"))),
        })
    }

    pub fn step(&mut self) -> Result<Diagnostics, EngineError> {
        each!(self, s => s.step())
    }

    /// [`Simulation::step_cancellable`].
    pub fn step_cancellable(&mut self, cancel: Cancel<'_>) -> Result<Diagnostics, EngineError> {
        each!(self, s => s.step_cancellable(cancel))
    }

    pub fn diagnostics(&self) -> Diagnostics {
        each!(self, s => s.diagnostics())
    }

    pub fn finished(&self) -> bool {
        each!(self, s => s.finished())
    }

    pub fn time(&self) -> f64 {
        each!(self, s => s.time())
    }

    /// The dimension, 1 to 3.
    pub fn dimension(&self) -> usize {
        match self {
            AnySimulation::D1(_) => 1,
            AnySimulation::D2(_) => 2,
            AnySimulation::D3(_) => 3,
        }
    }

    /// Walks the state the next step depends on, for a checkpoint's writer or reader
    /// ([`Simulation::visit_state`]).
    pub fn visit_state(
        &mut self,
        visitor: &mut dyn crate::checkpoint::StateVisitor,
    ) -> Result<(), EngineError> {
        each!(self, s => s.visit_state(visitor))
    }

    /// Densities, forces and the step limit again at a restored state ([`Simulation::reevaluate`]).
    pub fn reevaluate(&mut self) -> Result<(), EngineError> {
        each!(self, s => s.reevaluate())
    }

    /// Moves the end time (a run continued past its end, or a restored run whose case ends
    /// elsewhere); the steps already taken stay.
    pub fn set_end_time(&mut self, end: f64) {
        each!(self, s => s.cfg.numerics.time.end = end)
    }

    /// Whether the next step is shortened to land on the end time ([`Simulation::step`]): the
    /// last state that a longer run passes through too.
    pub fn next_step_lands_on_end(&self) -> bool {
        each!(self, s => s.next_step_lands_on_end())
    }

    pub fn end_time(&self) -> f64 {
        each!(self, s => s.config().numerics.time.end)
    }

    pub fn step_count(&self) -> u64 {
        each!(self, s => s.step_count())
    }

    pub fn particle_count(&self) -> usize {
        each!(self, s => s.particles().n_real)
    }

    pub fn refresh_state(&mut self) -> Result<(), EngineError> {
        self.refresh_state_cancellable(Cancel::NEVER)
    }

    /// [`Self::refresh_state`], polling `cancel` inside the density pass.
    pub fn refresh_state_cancellable(&mut self, cancel: Cancel<'_>) -> Result<(), EngineError> {
        each!(self, s => s.refresh_state_cancellable(cancel))
    }

    /// Wall time per phase and the pair count since the simulation was built.
    pub fn phase_times(&self) -> crate::timing::PhaseTimes {
        each!(self, s => *s.phase_times())
    }

    /// Number of wall particles.
    pub fn wall_count(&self) -> usize {
        each!(self, s => s.particles().n_wall)
    }

    /// Whether any wall block moves: otherwise the walls stay where they started.
    pub fn walls_move(&self) -> bool {
        each!(self, s => s.walls_move())
    }

    /// Whether the wall particles are at `given` (as [`Self::boundary_frame`] pads them),
    /// without building a frame.
    pub fn walls_at(&self, given: &[[f64; 3]]) -> bool {
        each!(self, s => {
            let p = s.particles();
            let walls = &p.x[p.n_real..p.n_persistent()];
            walls.len() == given.len() && walls.iter().zip(given).all(|(x, g)| pad(x) == *g)
        })
    }

    /// A snapshot of the wall particles (their extrapolated pressure and density included),
    /// borrowing the simulation's arrays where it can ([`Frame`]).
    pub fn boundary_frame(&self) -> Frame<'_> {
        each!(self, s => {
            let p = s.particles();
            let r = p.n_real..p.n_persistent();
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: padded(&p.x[r.clone()]),
                v: padded(&p.v[r.clone()]),
                rho: Cow::Borrowed(&p.rho[r.clone()]),
                p: Cow::Borrowed(&p.p[r.clone()]),
                u: or_zeros(if p.u.is_empty() { &[] } else { &p.u[r.clone()] }, p.n_wall),
                h: Cow::Borrowed(&p.h[r.clone()]),
                m: Cow::Borrowed(&p.m[r]),
            }
        })
    }

    /// A snapshot of the fluid particles with the state [`AnySimulation::refresh_state`] would
    /// give (density and pressure at the frame's positions), leaving the run as it is. With the
    /// continuity equation that is the EOS of the frame's densities (or, with EDAC, the
    /// pressures as they are), so no copy of the simulation is made (a copy would double the
    /// peak memory at every frame): the frame borrows all but the pressures ([`Frame`]).
    pub fn refreshed_frame(&self) -> Result<Frame<'_>, EngineError> {
        self.refreshed_frame_cancellable(Cancel::NEVER)
    }

    /// [`Self::refreshed_frame`], polling `cancel` inside the density pass of the copy.
    pub fn refreshed_frame_cancellable(
        &self,
        cancel: Cancel<'_>,
    ) -> Result<Frame<'_>, EngineError> {
        if !self.continuity() {
            let mut copy = self.clone();
            cancel.check(copy.step_count())?;
            each!(&mut copy, s => s.refresh_state_cancellable(cancel))?;
            return Ok(copy.frame().into_owned());
        }
        let mut f = self.frame();
        if let Some(p) = each!(self, s => s.refreshed_pressures()) {
            f.p = Cow::Owned(p);
        }
        Ok(f)
    }

    /// [`Self::frame`] of a simulation that is done with: it owns the simulation's arrays cut
    /// to the fluid particles instead of copying them, so that a run's final frame does not
    /// add to its peak. After [`Self::refresh_state`] it is the refreshed frame.
    pub fn into_frame(self) -> Frame<'static> {
        each!(self, s => {
            let (step, t) = (s.step_count(), s.time());
            let p = s.p;
            let n = p.n_real;
            let cut = |mut values: Vec<f64>| {
                values.truncate(n);
                Cow::Owned(values)
            };
            let u = if p.u.is_empty() { Cow::Owned(vec![0.0; n]) } else { cut(p.u) };
            let (rho, pressure, h, m) = (cut(p.rho), cut(p.p), cut(p.h), cut(p.m));
            Frame { step, t, x: owned_padded(p.x, n), v: owned_padded(p.v, n), rho, p: pressure, u, h, m }
        })
    }

    fn continuity(&self) -> bool {
        each!(self, s => s.config().numerics.density == DensityMethod::Continuity)
    }

    /// Every probe of `probes` at the current time ([`Simulation::sample_probes`]).
    pub fn sample_probes(
        &self,
        probes: &[crate::probe::Probe],
        cancel: Cancel<'_>,
    ) -> Result<Vec<crate::probe::ProbeValue>, EngineError> {
        each!(self, s => s.sample_probes(probes, cancel))
    }

    /// A snapshot of the fluid particles, borrowing the simulation's arrays where it can
    /// ([`Frame`]).
    pub fn frame(&self) -> Frame<'_> {
        each!(self, s => {
            let p = s.particles();
            let n = p.n_real;
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: padded(&p.x[..n]),
                v: padded(&p.v[..n]),
                rho: Cow::Borrowed(&p.rho[..n]),
                p: Cow::Borrowed(&p.p[..n]),
                u: or_zeros(if p.u.is_empty() { &[] } else { &p.u[..n] }, n),
                h: Cow::Borrowed(&p.h[..n]),
                m: Cow::Borrowed(&p.m[..n]),
            }
        })
    }
}
