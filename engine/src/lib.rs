//! `sph-engine`: the SPH numerics of the service, generic over the dimension `D` (1, 2, 3).
//!
//! A [`Simulation`] is built from a [`Config`] and [`InitialParticles`] (or, dimension-agnostic,
//! an [`AnySimulation`] from a [`Scene`]) and advanced with `step()`. The engine does no I/O and
//! is deterministic: the same input gives bit-identical results for any rayon thread count.

pub mod boundary;
pub mod cancel;
pub mod checkpoint;
pub mod config;
pub mod density;
pub mod diagnostics;
pub mod error;
pub mod forces;
mod integrator;
pub mod kernel;
pub mod lane;
pub mod neighbours;
pub mod particles;
pub mod physics;
pub mod probe;
pub mod reference;
pub mod scene;
pub mod simulation;
pub mod stability;
pub mod timestep;
pub mod timing;
pub mod vector;
pub mod wall_motion;
pub mod walls;

pub use boundary::{Boundary, Domain};
pub use cancel::Cancel;
pub use config::{
    Config, DensityMethod, Integrator, Numerics, Precision, SmoothingLength, TimeControl,
};
pub use diagnostics::Diagnostics;
pub use error::EngineError;
pub use kernel::Kernel;
pub use particles::{Particles, Vector};
pub use scene::{AnySimulation, Frame, Scene};
pub use simulation::{InitialParticles, InitialThermo, Simulation};
pub use timing::PhaseTimes;
