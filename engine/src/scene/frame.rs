//! [`Frame`]: a snapshot of particles, vectors padded to 3 components, that borrows the
//! simulation's arrays wherever they already have the frame's layout.
//!
//! A frame given to the observers is read and dropped before the next step, so it need not
//! copy the particles: at 1e6 particles in 3D a copied frame was the run's peak memory
//! (88 B per particle on top of the arrays, docs/performance.md, "Memory"). Densities,
//! pressures, smoothing lengths and masses are borrowed in every dimension, and positions and
//! velocities in 3D; in 1D and 2D these are padded copies. A frame that must outlive the
//! simulation (a recording's, a run's final one) is made owned with [`Frame::into_owned`].

use std::borrow::Cow;

use crate::diagnostics::pad;
use crate::vector::Vector;

/// A full snapshot of particles (the fluid's, or the walls'), vectors padded to 3 components.
/// `Frame<'static>` owns its arrays; a frame of a running simulation borrows them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame<'a> {
    pub step: u64,
    pub t: f64,
    pub x: Cow<'a, [[f64; 3]]>,
    pub v: Cow<'a, [[f64; 3]]>,
    pub rho: Cow<'a, [f64]>,
    pub p: Cow<'a, [f64]>,
    pub u: Cow<'a, [f64]>,
    pub h: Cow<'a, [f64]>,
    pub m: Cow<'a, [f64]>,
}

impl Frame<'_> {
    /// The same frame owning its arrays (a copy of those it borrowed).
    pub fn into_owned(self) -> Frame<'static> {
        Frame {
            step: self.step,
            t: self.t,
            x: Cow::Owned(self.x.into_owned()),
            v: Cow::Owned(self.v.into_owned()),
            rho: Cow::Owned(self.rho.into_owned()),
            p: Cow::Owned(self.p.into_owned()),
            u: Cow::Owned(self.u.into_owned()),
            h: Cow::Owned(self.h.into_owned()),
            m: Cow::Owned(self.m.into_owned()),
        }
    }

    /// An owned copy, the frame itself left as it is.
    pub fn to_owned_frame(&self) -> Frame<'static> {
        self.clone().into_owned()
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// Vectors as a frame holds them: borrowed in 3D (a `Vector<3>` is three f64 in a row), padded
/// copies in 1D and 2D.
pub(crate) fn padded<const D: usize>(vectors: &[Vector<D>]) -> Cow<'_, [[f64; 3]]> {
    if D == 3 {
        Cow::Borrowed(bytemuck::cast_slice(vectors))
    } else {
        Cow::Owned(vectors.iter().map(pad).collect())
    }
}

/// The first `n` of `vectors` as a frame owns them: the same allocation in 3D, padded copies in
/// 1D and 2D.
pub(crate) fn owned_padded<const D: usize>(
    mut vectors: Vec<Vector<D>>,
    n: usize,
) -> Cow<'static, [[f64; 3]]> {
    vectors.truncate(n);
    if D != 3 {
        // A cast of 1-vectors would succeed whenever n is a multiple of 3: pad them instead.
        return Cow::Owned(vectors.iter().map(pad).collect());
    }
    match bytemuck::allocation::try_cast_vec::<Vector<D>, [f64; 3]>(vectors) {
        Ok(same) => Cow::Owned(same),
        Err((_, vectors)) => Cow::Owned(vectors.iter().map(pad).collect()),
    }
}

/// A per-particle value the simulation may not keep (u without an energy equation): zeros then.
pub(crate) fn or_zeros(values: &[f64], n: usize) -> Cow<'_, [f64]> {
    if values.is_empty() {
        Cow::Owned(vec![0.0; n])
    } else {
        Cow::Borrowed(values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_3d_frame_borrows_the_vectors_and_a_2d_one_pads_them() {
        let x3 = vec![
            Vector::<3>::new(1.0, 2.0, 3.0),
            Vector::<3>::new(4.0, 5.0, 6.0),
        ];
        let p3 = padded(&x3);
        assert!(matches!(p3, Cow::Borrowed(_)));
        assert_eq!(&*p3, &[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        let x2 = vec![Vector::<2>::new(1.0, 2.0), Vector::<2>::new(4.0, 5.0)];
        let p2 = padded(&x2);
        assert!(matches!(p2, Cow::Owned(_)));
        assert_eq!(&*p2, &[[1.0, 2.0, 0.0], [4.0, 5.0, 0.0]]);
        let x1 = vec![Vector::<1>::new(7.0); 3];
        assert_eq!(&*padded(&x1), &[[7.0, 0.0, 0.0]; 3]);
        // Owned, cut to the first n: three 1-vectors are not one 3-vector.
        assert_eq!(&*owned_padded(x1, 3), &[[7.0, 0.0, 0.0]; 3]);
        assert_eq!(&*owned_padded(x2, 1), &[[1.0, 2.0, 0.0]]);
        assert_eq!(&*owned_padded(x3, 1), &[[1.0, 2.0, 3.0]]);
    }

    #[test]
    fn an_owned_frame_equals_the_borrowed_one() {
        let x = vec![Vector::<3>::new(1.0, 2.0, 3.0)];
        let rho = vec![1000.0];
        let f = Frame {
            step: 3,
            t: 0.5,
            x: padded(&x),
            v: padded(&x),
            rho: Cow::Borrowed(&rho),
            p: Cow::Borrowed(&rho),
            u: or_zeros(&[], 1),
            h: Cow::Borrowed(&rho),
            m: Cow::Borrowed(&rho),
        };
        let owned = f.to_owned_frame();
        assert!(matches!(owned.x, Cow::Owned(_)));
        assert_eq!(owned, f);
        assert_eq!(&*owned.u, &[0.0]);
        assert_eq!(owned.len(), 1);
    }
}
