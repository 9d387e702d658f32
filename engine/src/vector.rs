//! The vector type of the simulation's dimension, on its own so that the physics terms and the
//! particle store can both use it without importing each other.

use crate::lane::Lane;
use nalgebra::SVector;

/// A vector of the simulation's dimension.
pub type Vector<const D: usize> = SVector<f64, D>;

/// `a·b` of four pairs of vectors, one per lane (axis k of each in `a[k]`, `b[k]`), in the
/// order of nalgebra's `dot` and `norm_squared` for D ≤ 3 (`(x + y) + z`; in 1D `0 + x`), so
/// that each lane is bit for bit the scalar product of its vectors.
#[inline(always)]
pub fn dot_lanes<L: Lane, const D: usize>(a: &[L; D], b: &[L; D]) -> L {
    match D {
        1 => L::ZERO + a[0] * b[0],
        _ => {
            let mut sum = a[0] * b[0] + a[1] * b[1];
            for k in 2..D {
                sum += a[k] * b[k];
            }
            sum
        }
    }
}
