//! A dimension-agnostic description of a scene: its domain, its blocks of particles, and the
//! numerics and terms it runs with, which [`Scene::config`] hands to the engine as they are.
//!
//! `block.rs` turns blocks into initial particles (keeping the sites inside their `region/`),
//! `velocity_field.rs` holds their initial
//! velocity fields, `solid_layers.rs` the wall layers of `solid` axes, and `any_simulation.rs`
//! the [`AnySimulation`] that dispatches once on the dimension.

mod any_simulation;
mod block;
mod frame;
pub mod region;
mod solid_layers;
mod velocity_field;

pub use any_simulation::AnySimulation;
use block::Carving;
pub use block::{BlockKind, EnergyInjection, LatticeBlock, RadialVelocity};
pub use frame::Frame;
pub use velocity_field::VelocityField;

use crate::boundary::{Boundary, Domain};
use crate::cancel::Cancel;
use crate::config::{Config, Numerics};
use crate::error::EngineError;
use crate::particles::Vector;
use crate::physics::Terms;
use crate::simulation::InitialParticles;

/// Particles made between two polls of the cancellation hook in the set-up loops.
const SETUP_POLL: usize = 4096;

/// Everything needed to start a simulation, with vectors of `dimension` entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub dimension: usize,
    pub domain_min: Vec<f64>,
    pub domain_max: Vec<f64>,
    pub boundaries: Vec<Boundary>,
    pub blocks: Vec<LatticeBlock>,
    /// Kernel, smoothing length, density, integrator and time-step control.
    pub numerics: Numerics,
    /// The physics terms the scene enables.
    pub terms: Terms,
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
    /// The lattice particles of every block, and the wall layers of `solid` faces.
    pub fn particles<const D: usize>(&self) -> Result<InitialParticles<D>, EngineError> {
        self.particles_cancellable(Cancel::NEVER)
    }

    /// [`Self::particles`], polling `cancel` every [`SETUP_POLL`] particles.
    pub fn particles_cancellable<const D: usize>(
        &self,
        cancel: Cancel<'_>,
    ) -> Result<InitialParticles<D>, EngineError> {
        let mut init = InitialParticles::<D>::default();
        let gravity = self
            .terms
            .gravity
            .map_or_else(Vector::zeros, |g| g.vector::<D>());
        // Wall blocks with a region carve the fluid blocks they overlap.
        let carving = self
            .blocks
            .iter()
            .filter(|b| b.kind == BlockKind::Wall && b.region.is_some())
            .map(|wall| {
                let total = wall.counts.iter().product();
                let kept = wall.kept_sites(&[], cancel)?;
                Ok(Carving {
                    wall,
                    kept: kept.unwrap_or_else(|| vec![true; total]),
                })
            })
            .collect::<Result<Vec<_>, EngineError>>()?;
        for (b, block) in self.blocks.iter().enumerate() {
            let carving: &[Carving<'_>] = match block.kind {
                BlockKind::Fluid => &carving,
                BlockKind::Wall => &[],
            };
            block.fill(b, &self.terms, gravity, &mut init, carving, cancel)?;
        }
        self.solid_layers(&mut init, cancel)?;
        Ok(init)
    }

    /// The engine configuration in `D` dimensions.
    pub fn config<const D: usize>(&self) -> Result<Config<D>, EngineError> {
        if self.boundaries.len() != D {
            return Err(EngineError::InvalidScene("one boundary per axis".into()));
        }
        let mut boundaries = [Boundary::Periodic; D];
        boundaries.copy_from_slice(&self.boundaries);
        Ok(Config {
            domain: Domain {
                min: vector(&self.domain_min, "domain min")?,
                max: vector(&self.domain_max, "domain max")?,
                boundaries,
            },
            numerics: self.numerics,
            terms: self.terms,
        })
    }
}
