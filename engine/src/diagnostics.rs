//! Per-step integrals of the fluid particles: energies, linear and angular momentum, mass and
//! neighbour statistics. The internal energy of a Tait liquid is its elastic energy
//! `Σ m e(ρ)` (`physics/tait.rs`). Sums run sequentially in particle order, so they are bit-identical for
//! any thread count.

use rayon::prelude::*;

use crate::error::EngineError;
use crate::particles::{Particles, Vector};
use crate::physics::Eos;

/// The diagnostics of one step. Vectors are padded to 3 components (absent axes are 0);
/// angular momentum is about the origin (`L_z` only in 2D, 0 in 1D).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    pub step: u64,
    pub t: f64,
    /// The step that led to `t` (0 before the first step).
    pub dt: f64,
    pub kinetic_energy: f64,
    pub internal_energy: f64,
    pub potential_energy: f64,
    pub total_energy: f64,
    pub momentum: [f64; 3],
    pub angular_momentum: [f64; 3],
    pub mass: f64,
    pub mean_neighbours: f64,
    pub max_neighbours: u32,
}

/// Computes the diagnostics of the fluid particles of `p`.
pub fn measure<const D: usize>(
    p: &Particles<D>,
    eos: &Eos,
    gravity: Option<&Vector<D>>,
    step: u64,
    t: f64,
    dt: f64,
) -> Diagnostics {
    // Partial sums over fixed chunks, in parallel, added in chunk order: the same figures for
    // any number of threads.
    let s = (0..p.n_real.div_ceil(SUM_CHUNK))
        .into_par_iter()
        .map(|c| {
            sums(
                p,
                eos,
                gravity,
                c * SUM_CHUNK..((c + 1) * SUM_CHUNK).min(p.n_real),
            )
        })
        .collect::<Vec<_>>()
        .into_iter()
        .fold(Sums::default(), Sums::add);
    from_sums(&s, p.n_real, step, t, dt)
}

/// The diagnostics of `n` fluid particles from their sums.
pub(crate) fn from_sums(s: &Sums, n: usize, step: u64, t: f64, dt: f64) -> Diagnostics {
    let n = n.max(1) as f64;
    Diagnostics {
        step,
        t,
        dt,
        kinetic_energy: s.ke,
        internal_energy: s.ie,
        potential_energy: s.pe,
        total_energy: s.ke + s.ie + s.pe,
        momentum: s.mom,
        angular_momentum: s.ang,
        mass: s.mass,
        mean_neighbours: s.nsum as f64 / n,
        max_neighbours: s.nmax,
    }
}

/// The sums of [`measure`] over the fluid particles in `range`.
#[inline(never)]
pub(crate) fn sums<const D: usize>(
    p: &Particles<D>,
    eos: &Eos,
    gravity: Option<&Vector<D>>,
    range: std::ops::Range<usize>,
) -> Sums {
    let mut ke = 0.0;
    let mut ie = 0.0;
    let mut pe = 0.0;
    let mut mom = [0.0; 3];
    let mut ang = [0.0; 3];
    let mut mass = 0.0;
    let mut nsum = 0u64;
    let mut nmax = 0u32;
    for i in range {
        let m = p.m[i];
        let (x, v) = (pad(&p.x[i]), pad(&p.v[i]));
        mass += m;
        ke += 0.5 * m * p.v[i].norm_squared();
        ie += m * match eos {
            Eos::IdealGas(_) => p.u[i],
            Eos::Tait(t) => t.elastic_energy(p.rho[i]),
        };
        if let Some(g) = gravity {
            pe -= m * g.dot(&p.x[i]);
        }
        for k in 0..3 {
            mom[k] += m * v[k];
        }
        ang[0] += m * (x[1] * v[2] - x[2] * v[1]);
        ang[1] += m * (x[2] * v[0] - x[0] * v[2]);
        ang[2] += m * (x[0] * v[1] - x[1] * v[0]);
        let nb = p.neighbours.get(i).copied().unwrap_or(0);
        nsum += u64::from(nb);
        nmax = nmax.max(nb);
    }
    Sums {
        ke,
        ie,
        pe,
        mom,
        ang,
        mass,
        nsum,
        nmax,
    }
}

/// Particles per partial sum of [`measure`].
pub(crate) const SUM_CHUNK: usize = 1024;

/// The sums [`measure`] takes over the fluid particles.
#[derive(Default)]
pub(crate) struct Sums {
    ke: f64,
    ie: f64,
    pe: f64,
    mom: [f64; 3],
    ang: [f64; 3],
    mass: f64,
    nsum: u64,
    nmax: u32,
}

impl Sums {
    pub(crate) fn add(self, o: Sums) -> Sums {
        Sums {
            ke: self.ke + o.ke,
            ie: self.ie + o.ie,
            pe: self.pe + o.pe,
            mom: [0, 1, 2].map(|k| self.mom[k] + o.mom[k]),
            ang: [0, 1, 2].map(|k| self.ang[k] + o.ang[k]),
            mass: self.mass + o.mass,
            nsum: self.nsum + o.nsum,
            nmax: self.nmax.max(o.nmax),
        }
    }
}

/// `Err(NonFiniteDiagnostic)` naming the first integral of `d` that is not finite: a sum that
/// overflowed (an elastic energy of a very stiff liquid, say) while each particle's values
/// were finite would otherwise be recorded as garbage.
pub fn check_finite(d: &Diagnostics) -> Result<(), EngineError> {
    let vectors = [
        ("momentum", d.momentum),
        ("angular momentum", d.angular_momentum),
    ];
    let scalars = [
        ("kinetic energy", d.kinetic_energy),
        ("internal energy", d.internal_energy),
        ("potential energy", d.potential_energy),
        ("total energy", d.total_energy),
        ("mass", d.mass),
        ("mean neighbour count", d.mean_neighbours),
    ];
    let bad = scalars
        .into_iter()
        .chain(
            vectors
                .into_iter()
                .flat_map(|(q, v)| v.into_iter().map(move |x| (q, x))),
        )
        .find(|(_, x)| !x.is_finite());
    match bad {
        Some((quantity, value)) => Err(EngineError::NonFiniteDiagnostic {
            step: d.step,
            quantity,
            value,
        }),
        None => Ok(()),
    }
}

/// A vector padded to three components.
pub fn pad<const D: usize>(v: &Vector<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for k in 0..D.min(3) {
        out[k] = v[k];
    }
    out
}
