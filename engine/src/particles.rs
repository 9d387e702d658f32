//! The particle store: a structure of arrays.
//!
//! The first `n_real` entries are the fluid particles, then `n_wall` wall (boundary) particles,
//! then the ghost particles of the mirror walls (see `boundary.rs`), rebuilt before every
//! density evaluation. Fields that the case's numerics do not use stay empty (never
//! allocated): `u`/`du` only with an energy equation, `omega` only with adaptive h, `drho` only
//! with the continuity equation, `v_wall` only with wall particles and a term that reads it
//! (`Terms::uses_wall_velocity`). The terms' own states (switches, XSPH, transport velocity,
//! EDAC) are `Option`s in [`TermStates`], allocated by the terms that are on.

use crate::physics::state::Rated;
use crate::physics::TermStates;
pub use crate::vector::Vector;

/// The fewest particles an elementwise parallel pass hands one task: below it a pass runs
/// on the calling thread alone (waking a second thread for a few microseconds of work costs
/// more than it saves on the smallest cases). 512: on the EPYC of docs/performance.md the
/// passes over the anchor's 2,178 fluid particles then split over two threads, −3 to −7 %
/// per step against 4096 (no change on the Xeon measured before).
pub const PAR_MIN_LEN: usize = 512;

/// `v` cut into `count` runs of `len` (the last shorter), or into `count` empty runs if `v` is
/// empty: the per-task slices of an array a scene may lack, to zip with those of one it has.
pub fn cut<T>(v: &mut [T], len: usize, count: usize) -> Vec<&mut [T]> {
    if v.is_empty() {
        (0..count).map(|_| <&mut [T]>::default()).collect()
    } else {
        v.chunks_mut(len).collect()
    }
}

/// Structure-of-arrays particle state.
#[derive(Debug, Clone, Default)]
pub struct Particles<const D: usize> {
    /// Number of fluid particles.
    pub n_real: usize,
    /// Number of wall particles, at `n_real..n_real + n_wall`; ghosts follow.
    pub n_wall: usize,
    pub x: Vec<Vector<D>>,
    pub v: Vec<Vector<D>>,
    /// Acceleration (fluid particles only).
    pub a: Vec<Vector<D>>,
    pub m: Vec<f64>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    /// Sound speed.
    pub c: Vec<f64>,
    /// Specific internal energy.
    pub u: Vec<f64>,
    /// du/dt (fluid particles only).
    pub du: Vec<f64>,
    pub h: Vec<f64>,
    /// Grad-h correction Ω (adaptive h only; empty otherwise, meaning Ω = 1).
    pub omega: Vec<f64>,
    /// dρ/dt (continuity density only).
    pub drho: Vec<f64>,
    /// Neighbours within the particle's own support, from the last density pass.
    pub neighbours: Vec<u32>,
    /// Fastest signal velocity seen by the particle in the last force pass (for the CFL limit).
    pub v_sig: Vec<f64>,
    /// For a ghost, the particle it mirrors (`ghost_of[i - n_persistent()]`).
    pub ghost_of: Vec<u32>,
    /// The no-slip velocity ṽ of each wall particle (Adami 2012), `v_wall[w - n_real]`; empty
    /// unless the pair loop reads it (`Terms::uses_wall_velocity`).
    pub v_wall: Vec<Vector<D>>,
    /// The acceleration of each wall particle, `a_wall[w - n_real]`, for the wall pressure's
    /// `g − a_w` (only with moving walls: `wall_motion.rs`; empty otherwise, meaning 0).
    pub a_wall: Vec<Vector<D>>,
    /// The per-particle states of the enabled terms.
    pub states: TermStates<D>,
}

impl<const D: usize> Particles<D> {
    /// Total count, fluid plus ghosts.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Fluid plus wall particles: everything but the ghosts.
    pub fn n_persistent(&self) -> usize {
        self.n_real + self.n_wall
    }

    /// Drops the ghosts, keeping the fluid and wall particles.
    pub fn remove_ghosts(&mut self) {
        let n = self.n_persistent();
        self.x.truncate(n);
        self.v.truncate(n);
        self.m.truncate(n);
        self.rho.truncate(n);
        self.p.truncate(n);
        self.c.truncate(n);
        if !self.u.is_empty() {
            self.u.truncate(n);
        }
        self.h.truncate(n);
        if !self.omega.is_empty() {
            self.omega.truncate(n);
        }
        self.states.remove_ghosts(n);
        self.ghost_of.clear();
    }

    /// Appends a ghost mirroring fluid particle `of` at position `x` with velocity `v`.
    pub fn push_ghost(&mut self, of: usize, x: Vector<D>, v: Vector<D>) {
        self.x.push(x);
        self.v.push(v);
        self.m.push(self.m[of]);
        self.rho.push(self.rho[of]);
        self.p.push(self.p[of]);
        self.c.push(self.c[of]);
        if !self.u.is_empty() {
            self.u.push(self.u[of]);
        }
        self.h.push(self.h[of]);
        if !self.omega.is_empty() {
            self.omega.push(self.omega[of]);
        }
        self.states.push_ghost(of);
        self.ghost_of.push(of as u32);
    }

    /// Copies the thermodynamic state of every ghost's parent onto the ghost.
    pub fn refresh_ghosts(&mut self) {
        for (k, &of) in self.ghost_of.iter().enumerate() {
            let (g, of) = (self.n_persistent() + k, of as usize);
            self.rho[g] = self.rho[of];
            self.p[g] = self.p[of];
            self.c[g] = self.c[of];
            if !self.u.is_empty() {
                self.u[g] = self.u[of];
            }
            self.h[g] = self.h[of];
            if !self.omega.is_empty() {
                self.omega[g] = self.omega[of];
            }
        }
        let first = self.n_persistent();
        self.states.refresh_ghosts(first, &self.ghost_of);
    }

    /// The values the integrators advance by a rate of the pair loop (docs/numerics.md, "Time
    /// integration"): u by du/dt (energy equation), ρ by dρ/dt (continuity density), and the
    /// terms' (P by EDAC's dp/dt, the switches' coefficients); only those the case has.
    pub fn rated(&mut self) -> Vec<Rated<'_>> {
        let Particles {
            u,
            du,
            rho,
            drho,
            p,
            states,
            ..
        } = self;
        let mut out = Vec::with_capacity(5);
        for (value, rate) in [(u, &*du), (rho, &*drho)] {
            if !rate.is_empty() {
                out.push(Rated {
                    value: &mut value[..rate.len()],
                    rate,
                    bounds: None,
                });
            }
        }
        states.rated(p, &mut out);
        out
    }

    /// Bytes held by the particle arrays (capacity), for memory reports.
    pub fn bytes(&self) -> usize {
        let v = std::mem::size_of::<Vector<D>>();
        let f = std::mem::size_of::<f64>();
        (self.x.capacity() + self.v.capacity() + self.a.capacity()) * v
            + (self.m.capacity()
                + self.rho.capacity()
                + self.p.capacity()
                + self.c.capacity()
                + self.u.capacity()
                + self.du.capacity()
                + self.h.capacity()
                + self.omega.capacity()
                + self.drho.capacity()
                + self.v_sig.capacity())
                * f
            + (self.v_wall.capacity() + self.a_wall.capacity()) * v
            + (self.neighbours.capacity() + self.ghost_of.capacity()) * 4
            + self.states.bytes()
    }
}
