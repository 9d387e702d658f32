//! The vector type of the simulation's dimension, on its own so that the physics terms and the
//! particle store can both use it without importing each other.

use nalgebra::SVector;

/// A vector of the simulation's dimension.
pub type Vector<const D: usize> = SVector<f64, D>;
