//! The domain's faces: periodic axes and mirror walls.
//!
//! A **periodic** axis wraps positions into `[min, max)` and separations to the minimum image
//! (in `neighbours.rs`).
//!
//! A **wall** axis has a reflecting, free-slip wall at each face, modelled with mirror ghost
//! particles (Libersky et al. 1993; Monaghan 1994 §4): every fluid particle closer to a face
//! than the ghost band gets a ghost at its mirror image with the normal velocity reversed and the
//! same mass, density, pressure, energy and smoothing length. A lattice placed half a spacing
//! from the face continues across it exactly, so a gas at rest next to a wall feels no net force.
//! Corners get ghosts of ghosts. A particle that nonetheless crosses a face is reflected back.

use crate::particles::{Particles, Vector};

/// What happens at the two faces of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    Periodic,
    /// Mirror ghosts (free-slip, reflecting): for gases.
    Wall,
    /// Layers of wall particles just outside both faces (Adami 2012): for liquids.
    Solid,
    /// Nothing at the faces; walls come from wall blocks. A fluid particle outside the domain
    /// ends the run.
    None,
}

/// The simulation box.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain<const D: usize> {
    pub min: Vector<D>,
    pub max: Vector<D>,
    pub boundaries: [Boundary; D],
}

impl<const D: usize> Domain<D> {
    pub fn width(&self) -> Vector<D> {
        self.max - self.min
    }

    pub fn periodic(&self) -> [bool; D] {
        self.boundaries.map(|b| b == Boundary::Periodic)
    }

    /// Brings a drifted particle back into the domain: wraps periodic axes, reflects off walls
    /// (position mirrored, normal velocity reversed).
    pub fn confine(&self, x: &mut Vector<D>, v: &mut Vector<D>) {
        for k in 0..D {
            let (lo, hi) = (self.min[k], self.max[k]);
            match self.boundaries[k] {
                Boundary::Periodic => {
                    if x[k] < lo || x[k] >= hi {
                        let w = hi - lo;
                        let mut y = lo + (x[k] - lo).rem_euclid(w);
                        if y >= hi {
                            y = lo;
                        }
                        x[k] = y;
                    }
                }
                Boundary::Solid | Boundary::None => {}
                Boundary::Wall => {
                    if x[k] < lo {
                        x[k] = (2.0 * lo - x[k]).min(hi);
                        v[k] = v[k].abs();
                    } else if x[k] > hi {
                        x[k] = (2.0 * hi - x[k]).max(lo);
                        v[k] = -v[k].abs();
                    }
                }
            }
        }
    }

    /// The box the neighbour grid must cover: the domain, widened by `band` on non-periodic
    /// axes (ghosts and wall layers lie outside).
    pub fn grid_box(&self, band: f64) -> (Vector<D>, Vector<D>) {
        let mut lo = self.min;
        let mut hi = self.max;
        for k in 0..D {
            if self.boundaries[k] != Boundary::Periodic {
                lo[k] -= band;
                hi[k] += band;
            }
        }
        (lo, hi)
    }

    /// Replaces the ghosts of `p` by mirror images of every particle (fluid or ghost already
    /// made, so corners are covered) within `band` of a wall face.
    pub fn make_ghosts(&self, p: &mut Particles<D>, band: f64) {
        p.remove_ghosts();
        for k in 0..D {
            if self.boundaries[k] != Boundary::Wall {
                continue;
            }
            let n = p.len();
            let persistent = p.n_persistent();
            for i in 0..n {
                let of = if i < persistent {
                    i
                } else {
                    p.ghost_of[i - persistent] as usize
                };
                for face in [self.min[k], self.max[k]] {
                    if (p.x[i][k] - face).abs() < band {
                        let mut x = p.x[i];
                        let mut v = p.v[i];
                        x[k] = 2.0 * face - x[k];
                        v[k] = -v[k];
                        p.push_ghost(of, x, v);
                    }
                }
            }
        }
    }

    /// Fills the ghost entries `vel[n_real..]` from their parents' `vel`, keeping the mirror
    /// relation: the component normal to each face a ghost was mirrored across is reversed.
    pub fn mirror_velocities(&self, p: &Particles<D>, vel: &mut [Vector<D>]) {
        for (k, &of) in p.ghost_of.iter().enumerate() {
            let g = p.n_persistent() + k;
            let mut v = vel[of as usize];
            for ax in 0..D {
                // The ghost's position tells which faces it was mirrored across.
                if self.boundaries[ax] == Boundary::Wall
                    && (p.x[g][ax] < self.min[ax] || p.x[g][ax] > self.max[ax])
                {
                    v[ax] = -v[ax];
                }
            }
            vel[g] = v;
        }
    }
}
