//! Uniform gravity, `a = g` on every fluid particle, with the potential energy `−Σ m g·x`.
//!
//! Stored with three components whatever the dimension, so that the scene and the terms that
//! carry it stay free of `D`; [`Gravity::vector`] gives the first `D`.

use crate::particles::Vector;

/// A uniform gravitational acceleration (m/s²); the components past the dimension are 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity(pub [f64; 3]);

impl Gravity {
    /// From one to three components, the missing ones 0.
    ///
    /// # Panics
    /// With more than three components.
    pub fn from_components(g: &[f64]) -> Gravity {
        let mut components = [0.0; 3];
        components[..g.len()].copy_from_slice(g);
        Gravity(components)
    }

    /// The acceleration in `D` dimensions (its first `D` components).
    #[inline]
    pub fn vector<const D: usize>(&self) -> Vector<D> {
        Vector::<D>::from_fn(|k, _| self.0[k])
    }
}
