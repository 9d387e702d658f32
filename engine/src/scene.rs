//! A dimension-agnostic description of a scene, and [`AnySimulation`], which dispatches once on
//! the dimension to one of the three compiled engines.

use crate::boundary::{Boundary, Domain};
use crate::config::{Config, DensityMethod, Integrator, SmoothingLength, TimeControl};
use crate::diagnostics::{pad, Diagnostics};
use crate::error::EngineError;
use crate::kernel::Kernel;
use crate::particles::Vector;
use crate::physics::{IdealGas, Price2008, Terms, Viscosity};
use crate::simulation::{InitialParticles, InitialThermo, Simulation};

/// A box filled with a lattice: particles at `min + (i + ½) spacing` for `i < counts` on every
/// axis, each of mass `density · spacing^d`.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeBlock {
    pub min: Vec<f64>,
    pub counts: Vec<usize>,
    pub spacing: f64,
    pub density: f64,
    pub thermo: InitialThermo,
    pub velocity: Vec<f64>,
}

/// Everything needed to start a simulation, with vectors of `dimension` entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub dimension: usize,
    pub domain_min: Vec<f64>,
    pub domain_max: Vec<f64>,
    pub boundaries: Vec<Boundary>,
    pub blocks: Vec<LatticeBlock>,
    pub kernel: Kernel,
    pub eta: f64,
    pub smoothing: SmoothingLength,
    pub density: DensityMethod,
    pub integrator: Integrator,
    pub time: TimeControl,
    pub eos: IdealGas,
    pub viscosity: Option<Viscosity>,
    pub conductivity: Option<Price2008>,
    pub gravity: Option<Vec<f64>>,
}

fn vector<const D: usize>(v: &[f64], what: &str) -> Result<Vector<D>, EngineError> {
    if v.len() != D {
        return Err(EngineError::InvalidScene(format!(
            "{what} has {} components, expected {D}",
            v.len()
        )));
    }
    Ok(Vector::<D>::from_iterator(v.iter().copied()))
}

impl Scene {
    /// The lattice particles of every block.
    pub fn particles<const D: usize>(&self) -> Result<InitialParticles<D>, EngineError> {
        let mut init = InitialParticles::<D>::default();
        for (b, block) in self.blocks.iter().enumerate() {
            let min = vector::<D>(&block.min, &format!("block {b} min"))?;
            let vel = vector::<D>(&block.velocity, &format!("block {b} velocity"))?;
            if block.counts.len() != D {
                return Err(EngineError::InvalidScene(format!("block {b} counts")));
            }
            let mass = block.density * block.spacing.powi(D as i32);
            let total: usize = block.counts.iter().product();
            let mut idx = [0usize; D];
            for _ in 0..total {
                let mut x = min;
                for k in 0..D {
                    x[k] += (idx[k] as f64 + 0.5) * block.spacing;
                }
                init.x.push(x);
                init.v.push(vel);
                init.m.push(mass);
                init.rho.push(block.density);
                init.thermo.push(block.thermo);
                for k in 0..D {
                    idx[k] += 1;
                    if idx[k] < block.counts[k] {
                        break;
                    }
                    idx[k] = 0;
                }
            }
        }
        Ok(init)
    }

    /// The engine configuration in `D` dimensions.
    pub fn config<const D: usize>(&self) -> Result<Config<D>, EngineError> {
        if self.boundaries.len() != D {
            return Err(EngineError::InvalidScene("one boundary per axis".into()));
        }
        let mut boundaries = [Boundary::Periodic; D];
        boundaries.copy_from_slice(&self.boundaries);
        let gravity = match &self.gravity {
            Some(g) => Some(vector::<D>(g, "gravity")?),
            None => None,
        };
        Ok(Config {
            domain: Domain {
                min: vector(&self.domain_min, "domain min")?,
                max: vector(&self.domain_max, "domain max")?,
                boundaries,
            },
            kernel: self.kernel,
            eta: self.eta,
            smoothing: self.smoothing,
            density: self.density,
            terms: Terms {
                eos: self.eos,
                viscosity: self.viscosity,
                conductivity: self.conductivity,
                gravity,
            },
            integrator: self.integrator,
            time: self.time,
        })
    }
}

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
        Ok(match scene.dimension {
            1 => AnySimulation::D1(Simulation::new(scene.config()?, scene.particles()?)?),
            2 => AnySimulation::D2(Simulation::new(scene.config()?, scene.particles()?)?),
            3 => AnySimulation::D3(Simulation::new(scene.config()?, scene.particles()?)?),
            d => return Err(EngineError::InvalidScene(format!("dimension {d}"))),
        })
    }

    pub fn step(&mut self) -> Result<Diagnostics, EngineError> {
        each!(self, s => s.step())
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

    pub fn end_time(&self) -> f64 {
        each!(self, s => s.config().time.end)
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
                u: p.u[..n].to_vec(),
                h: p.h[..n].to_vec(),
                m: p.m[..n].to_vec(),
            }
        })
    }
}
