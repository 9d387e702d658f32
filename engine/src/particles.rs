//! The particle store: a structure of arrays.
//!
//! The first `n_real` entries are the fluid particles, then `n_wall` wall (boundary) particles,
//! then the ghost particles of the mirror walls (see `boundary.rs`), rebuilt before every
//! density evaluation. Fields that the case's physics does not use stay empty (never
//! allocated): `u`/`du` only with an energy equation, `omega` only with adaptive h, `drho` only
//! with the continuity equation, `v_wall` only with wall particles, `xsph` only with XSPH,
//! `alpha`/`dalpha` only with a viscosity switch, `alpha_u`/`dalpha_u` only with a conductivity
//! switch.
//! `a_transport`/`v_shift` only with the transport velocity, `dp` only with EDAC.

use nalgebra::SVector;

/// The fewest particles an elementwise parallel pass hands one task: below it a pass runs
/// on the calling thread alone (waking a second thread for a few microseconds of work costs
/// more than it saves on the small cases).
pub const PAR_MIN_LEN: usize = 4096;

/// `v` cut into `count` runs of `len` (the last shorter), or into `count` empty runs if `v` is
/// empty: the per-task slices of an array a scene may lack, to zip with those of one it has.
pub fn cut<T>(v: &mut [T], len: usize, count: usize) -> Vec<&mut [T]> {
    if v.is_empty() {
        (0..count).map(|_| <&mut [T]>::default()).collect()
    } else {
        v.chunks_mut(len).collect()
    }
}

/// A vector of the simulation's dimension.
pub type Vector<const D: usize> = SVector<f64, D>;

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
    /// The no-slip velocity ṽ of each wall particle (Adami 2012), `v_wall[w - n_real]`.
    pub v_wall: Vec<Vector<D>>,
    /// The XSPH velocity correction of each fluid particle.
    pub xsph: Vec<Vector<D>>,
    /// Per-particle artificial-viscosity coefficient α (viscosity switch only; fluid, walls and
    /// ghosts, so pairs can average it).
    pub alpha: Vec<f64>,
    /// dα/dt (viscosity switch only; fluid particles).
    pub dalpha: Vec<f64>,
    /// Per-particle conductivity coefficient α_u (conductivity switch only; fluid, walls and
    /// ghosts).
    pub alpha_u: Vec<f64>,
    /// dα_u/dt (conductivity switch only; fluid particles).
    pub dalpha_u: Vec<f64>,
    /// The background-pressure acceleration â of each fluid particle (transport velocity).
    pub a_transport: Vec<Vector<D>>,
    /// ṽ − v of each fluid particle in its last drift (transport velocity).
    pub v_shift: Vec<Vector<D>>,
    /// dp/dt of each fluid particle (EDAC only: its pressure is then a state of its own).
    pub dp: Vec<f64>,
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
        if !self.alpha.is_empty() {
            self.alpha.truncate(n);
        }
        if !self.alpha_u.is_empty() {
            self.alpha_u.truncate(n);
        }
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
        if !self.alpha.is_empty() {
            self.alpha.push(self.alpha[of]);
        }
        if !self.alpha_u.is_empty() {
            self.alpha_u.push(self.alpha_u[of]);
        }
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
            if !self.alpha.is_empty() {
                self.alpha[g] = self.alpha[of];
            }
            if !self.alpha_u.is_empty() {
                self.alpha_u[g] = self.alpha_u[of];
            }
        }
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
                + self.v_sig.capacity()
                + self.alpha.capacity()
                + self.dalpha.capacity()
                + self.alpha_u.capacity()
                + self.dalpha_u.capacity()
                + self.dp.capacity())
                * f
            + (self.v_wall.capacity()
                + self.xsph.capacity()
                + self.a_transport.capacity()
                + self.v_shift.capacity())
                * v
            + (self.neighbours.capacity() + self.ghost_of.capacity()) * 4
    }
}
