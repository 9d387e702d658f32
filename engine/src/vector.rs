//! The vector type of the simulation's dimension, on its own so that the physics terms and the
//! particle store can both use it without importing each other.

use nalgebra::SVector;
use wide::f64x4;

/// A vector of the simulation's dimension.
pub type Vector<const D: usize> = SVector<f64, D>;

/// `a·b` of four pairs of vectors, one per lane (axis k of each in `a[k]`, `b[k]`), in the
/// order of nalgebra's `dot` and `norm_squared` for D ≤ 3 (`(x + y) + z`; in 1D `0 + x`), so
/// that each lane is bit for bit the scalar product of its vectors.
#[inline(always)]
pub fn dot_lanes<const D: usize>(a: &[f64x4; D], b: &[f64x4; D]) -> f64x4 {
    match D {
        1 => f64x4::ZERO + a[0] * b[0],
        _ => {
            let mut sum = a[0] * b[0] + a[1] * b[1];
            for k in 2..D {
                sum += a[k] * b[k];
            }
            sum
        }
    }
}
