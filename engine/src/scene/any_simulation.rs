//! [`AnySimulation`]: a simulation of any dimension, which dispatches once on the dimension to
//! one of the three compiled engines, and the [`Frame`] snapshots it gives of its particles.

use super::Scene;
use crate::cancel::Cancel;
use crate::config::DensityMethod;
use crate::diagnostics::{pad, Diagnostics};
use crate::error::EngineError;
use crate::simulation::Simulation;

/// A full snapshot of the fluid particles, vectors padded to 3 components.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub t: f64,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    pub u: Vec<f64>,
    pub h: Vec<f64>,
    pub m: Vec<f64>,
}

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
        each!(self, s => s.refresh_state())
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

    /// A snapshot of the wall particles (their extrapolated pressure and density included).
    pub fn boundary_frame(&self) -> Frame {
        each!(self, s => {
            let p = s.particles();
            let r = p.n_real..p.n_persistent();
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: p.x[r.clone()].iter().map(pad).collect(),
                v: p.v[r.clone()].iter().map(pad).collect(),
                rho: p.rho[r.clone()].to_vec(),
                p: p.p[r.clone()].to_vec(),
                u: if p.u.is_empty() { vec![0.0; p.n_wall] } else { p.u[r.clone()].to_vec() },
                h: p.h[r.clone()].to_vec(),
                m: p.m[r].to_vec(),
            }
        })
    }

    /// A snapshot of the fluid particles with the state [`AnySimulation::refresh_state`] would
    /// give (density and pressure at the frame's positions), leaving the run as it is. With the
    /// continuity equation that is the EOS of the frame's densities, so no copy of the
    /// simulation is made (a copy would double the peak memory at every frame).
    pub fn refreshed_frame(&self) -> Result<Frame, EngineError> {
        self.refreshed_frame_cancellable(Cancel::NEVER)
    }

    /// [`Self::refreshed_frame`], polling `cancel` inside the density pass of the copy.
    pub fn refreshed_frame_cancellable(&self, cancel: Cancel<'_>) -> Result<Frame, EngineError> {
        let continuity = each!(self, s => s.config().numerics.density == DensityMethod::Continuity);
        if !continuity {
            let mut copy = self.clone();
            cancel.check(copy.step_count())?;
            each!(&mut copy, s => s.refresh_state_cancellable(cancel))?;
            return Ok(copy.frame());
        }
        let mut f = self.frame();
        let eos = each!(self, s => s.config().terms.eos);
        for i in 0..f.rho.len() {
            f.p[i] = eos.pressure_and_sound_speed(f.rho[i], f.u[i]).0;
        }
        Ok(f)
    }

    /// Every probe of `probes` at the current time ([`Simulation::sample_probes`]).
    pub fn sample_probes(
        &self,
        probes: &[crate::probe::Probe],
        cancel: Cancel<'_>,
    ) -> Result<Vec<crate::probe::ProbeValue>, EngineError> {
        each!(self, s => s.sample_probes(probes, cancel))
    }

    /// A snapshot of the fluid particles.
    pub fn frame(&self) -> Frame {
        each!(self, s => {
            let p = s.particles();
            let n = p.n_real;
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: p.x[..n].iter().map(pad).collect(),
                v: p.v[..n].iter().map(pad).collect(),
                rho: p.rho[..n].to_vec(),
                p: p.p[..n].to_vec(),
                u: if p.u.is_empty() { vec![0.0; n] } else { p.u[..n].to_vec() },
                h: p.h[..n].to_vec(),
                m: p.m[..n].to_vec(),
            }
        })
    }
}
