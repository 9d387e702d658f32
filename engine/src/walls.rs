//! The state of the wall particles before each force evaluation: pressure, density and sound
//! speed extrapolated from the fluid, and the no-slip velocity (`physics/adami2012_wall.rs`).

use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::{Candidate, CellGrid};
use crate::particles::{cut, Particles, Vector};
use crate::physics::adami2012_wall::WallSums;
use crate::physics::{Eos, Terms};

/// Sets `p`, `rho`, `c` (and `u` for a gas) of every wall particle and, when the pair loop
/// reads it, its no-slip velocity, from the fluid particles within its support; `vel` are the
/// velocities the forces will use, the walls' included (`p.v` may be empty meanwhile:
/// `Simulation::with_force_velocities`).
pub fn update<const D: usize>(
    p: &mut Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms,
) {
    let (n, nw) = (p.n_real, p.n_wall);
    let g = terms
        .gravity
        .map_or_else(Vector::zeros, |g| g.vector::<D>());
    let has_u = !p.u.is_empty();
    // The states read the fluid's entries and write the walls': split each array between them.
    let Particles {
        x,
        h,
        rho,
        p: pressure,
        c,
        u,
        v_wall,
        a_wall,
        ..
    } = p;
    let a_wall: &[Vector<D>] = a_wall;
    // Kept only for the term that reads it (a branch may have turned that term on).
    if terms.uses_wall_velocity() {
        v_wall.resize(nw, Vector::zeros());
    } else {
        *v_wall = Vec::new();
    }
    let (x, h) = (&x[..], &h[..]);
    let (rho_f, rho_w) = rho.split_at_mut(n);
    let (p_f, p_w) = pressure.split_at_mut(n);
    let (u_f, u_w) = if has_u {
        u.split_at_mut(n)
    } else {
        (&mut [][..], &mut [][..])
    };
    let (rho_f, p_f, u_f): (&[f64], &[f64], &[f64]) = (rho_f, p_f, u_f);
    // Most wall particles of a tank see no fluid, or sit above the surface at P = 0: their
    // state is that of a fixed pressure, computed once here rather than with two `pow`s each.
    let tait_at = |t: &crate::physics::Tait, pw: f64| {
        let rho = t.density(pw);
        (pw, rho, t.pressure_and_sound_speed(rho).1)
    };
    let fixed = match terms.eos {
        Eos::Tait(t) => Some((
            tait_at(&t, t.background_pressure.max(0.0)),
            tait_at(&t, 0.0),
        )),
        Eos::IdealGas(_) => None,
    };
    // Most wall particles of a 3D tank have no fluid within reach: their search is not made.
    let reach = kernel.support() * h[n..n + nw].iter().copied().fold(0.0, f64::max);
    let near_fluid = grid.near_below(n, reach);
    let state_of = |w: usize, buf: &mut Vec<Candidate>| {
        let h = h[w];
        let mut sums = WallSums::<D>::new();
        let mut u_sum = 0.0;
        // Fluid only (indices below n): cells of wall particles are skipped at once.
        let support = kernel.support() * h;
        if near_fluid.may_meet(&x[w]) {
            near_fluid.for_each_within_buffered(x, &x[w], support, buf, |f, r_wf, r2| {
                let wf = kernel.w(r2.sqrt(), h, D);
                sums.add(wf, p_f[f], rho_f[f], &r_wf, &vel[f]);
                if has_u {
                    u_sum += u_f[f] * wf;
                }
            });
        }
        let v_wall = sums.no_slip_velocity(&vel[w]);
        match terms.eos {
            Eos::Tait(t) => {
                // A wall holds no tension (absolute pressure ≥ 0, as for the gas below).
                // Above a free surface the hydrostatic term extrapolates −ρ0 |g| Δz into
                // the air; such wall particles would suck the surface onto the wall and
                // through a corner (dam_break_3d leaked so at t ≈ 0.4).
                let pw = sums
                    .pressure(&body_force(&g, a_wall, w - n))
                    .unwrap_or(t.background_pressure)
                    .max(0.0);
                let (pw, rho, c) = match fixed {
                    Some((bg, _)) if pw == bg.0 => bg,
                    Some((_, zero)) if pw == 0.0 => zero,
                    _ => tait_at(&t, pw),
                };
                (pw, Some(rho), c, 0.0, v_wall)
            }
            Eos::IdealGas(gas) => {
                // A gas next to wall particles: the wall takes the local gas state.
                let pw = if sums.w > 0.0 {
                    sums.pressure(&body_force(&g, a_wall, w - n))
                        .unwrap_or(0.0)
                        .max(0.0)
                } else {
                    0.0
                };
                if pw > 0.0 {
                    let u = u_sum / sums.w;
                    let rho = (pw / ((gas.gamma - 1.0) * u.max(f64::MIN_POSITIVE)))
                        .max(f64::MIN_POSITIVE);
                    let (_, c) = gas.pressure_and_sound_speed(rho, u);
                    (pw, Some(rho), c, u, v_wall)
                } else if sums.w > 0.0 {
                    // An extrapolated tension (under gravity, at the top of a box), held at
                    // P = 0: the wall keeps its density, as the density of a gas at P = 0
                    // would be 0 and its P/ρ² in the pair loop 0/0 (every such case gave NaN).
                    (0.0, None, 0.0, u_sum / sums.w, v_wall)
                } else {
                    // No gas in reach: the wall keeps its density.
                    (0.0, None, 0.0, 0.0, v_wall)
                }
            }
        }
    };
    // Each task computes a run of wall particles and stores their states into its own slices.
    let count = nw.div_ceil(RUN);
    let u_len = nw.min(u_w.len());
    let mut u_runs = cut(&mut u_w[..u_len], RUN, count).into_iter();
    let mut v_wall_runs = cut(v_wall, RUN, count).into_iter();
    let runs: Vec<WallRun<'_, D>> = p_w[..nw]
        .chunks_mut(RUN)
        .zip(rho_w[..nw].chunks_mut(RUN))
        .zip(c[n..n + nw].chunks_mut(RUN))
        .enumerate()
        .map(|(k, ((p, rho), c))| WallRun {
            start: k * RUN,
            p,
            rho,
            c,
            u: u_runs.next().unwrap_or_default(),
            v_wall: v_wall_runs.next().unwrap_or_default(),
        })
        .collect();
    runs.into_par_iter().for_each(|run| run.fill(n, &state_of));
}

/// `g − a_w` of wall `k` (Adami 2012 eq. 27): its acceleration only when walls move.
#[inline]
fn body_force<const D: usize>(g: &Vector<D>, a_wall: &[Vector<D>], k: usize) -> Vector<D> {
    match a_wall.get(k) {
        Some(a) => g - a,
        None => *g,
    }
}

/// Wall particles per task.
const RUN: usize = 128;

/// One task's slices of the wall particles' states, from wall `start` (`w − n_real`) on.
struct WallRun<'a, const D: usize> {
    start: usize,
    p: &'a mut [f64],
    rho: &'a mut [f64],
    c: &'a mut [f64],
    u: &'a mut [f64],
    /// Empty when the pair loop does not read ṽ.
    v_wall: &'a mut [Vector<D>],
}

/// `(p, ρ, c, u, ṽ)` of a wall particle; `ρ` is `None` where it keeps its own.
type WallState<const D: usize> = (f64, Option<f64>, f64, f64, Vector<D>);

impl<const D: usize> WallRun<'_, D> {
    fn fill(
        self,
        n: usize,
        state_of: &(impl Fn(usize, &mut Vec<Candidate>) -> WallState<D> + Sync),
    ) {
        // The candidates' buffer of the fluid search, one per task.
        let mut buf = Vec::new();
        for k in 0..self.p.len() {
            let (pw, rho, c, u, v_wall) = state_of(n + self.start + k, &mut buf);
            self.p[k] = pw;
            if let Some(rho) = rho {
                self.rho[k] = rho;
            }
            self.c[k] = c;
            if !self.u.is_empty() {
                self.u[k] = u;
            }
            if !self.v_wall.is_empty() {
                self.v_wall[k] = v_wall;
            }
        }
    }
}
