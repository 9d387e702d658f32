//! The state of the wall particles before each force evaluation: pressure, density and sound
//! speed extrapolated from the fluid, and the no-slip velocity (`physics/adami2012_wall.rs`).

use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::CellGrid;
use crate::particles::{Particles, Vector};
use crate::physics::adami2012_wall::WallSums;
use crate::physics::{Eos, Terms};

/// Wall particles whose states are computed and held at once.
const STATES_BLOCK: usize = 16_384;

/// Sets `p`, `rho`, `c` (and `u` for a gas) of every wall particle and its no-slip velocity,
/// from the fluid particles within its support; `vel` are the velocities the forces will use.
pub fn update<const D: usize>(
    p: &mut Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms<D>,
) {
    let (n, nw) = (p.n_real, p.n_wall);
    let g = terms.gravity.unwrap_or_else(Vector::zeros);
    let pr: &Particles<D> = p;
    let has_u = !pr.u.is_empty();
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
    // In blocks, as the force rates, so that the states held at once stay small beside the
    // particle arrays (at 1e6 particles, half of them wall, a single Vec of all was 30 MB).
    for block in (n..n + nw).step_by(STATES_BLOCK) {
        let pr: &Particles<D> = p;
        let states: Vec<(f64, f64, f64, f64, Vector<D>)> = (block
            ..(block + STATES_BLOCK).min(n + nw))
            .into_par_iter()
            .map(|w| {
                let h = pr.h[w];
                let mut sums = WallSums::<D>::new();
                let mut u_sum = 0.0;
                // Fluid only (indices below n): cells of wall particles are skipped at once.
                let support = kernel.support() * h;
                grid.for_each_within_below(&pr.x, &pr.x[w], support, n, |f, r_wf, r2| {
                    let wf = kernel.w(r2.sqrt(), h, D);
                    sums.add(wf, pr.p[f], pr.rho[f], &r_wf, &vel[f]);
                    if has_u {
                        u_sum += pr.u[f] * wf;
                    }
                });
                let v_wall = sums.no_slip_velocity(&pr.v[w]);
                match terms.eos {
                    Eos::Tait(t) => {
                        // A wall holds no tension (absolute pressure ≥ 0, as for the gas below).
                        // Above a free surface the hydrostatic term extrapolates −ρ0 |g| Δz into
                        // the air; such wall particles would suck the surface onto the wall and
                        // through a corner (dam_break_3d leaked so at t ≈ 0.4).
                        let pw = sums.pressure(&g).unwrap_or(t.background_pressure).max(0.0);
                        let (pw, rho, c) = match fixed {
                            Some((bg, _)) if pw == bg.0 => bg,
                            Some((_, zero)) if pw == 0.0 => zero,
                            _ => tait_at(&t, pw),
                        };
                        (pw, rho, c, 0.0, v_wall)
                    }
                    Eos::IdealGas(gas) => {
                        // A gas next to wall particles: the wall takes the local gas state.
                        if sums.w > 0.0 {
                            let pw = sums.pressure(&g).unwrap_or(0.0).max(0.0);
                            let u = u_sum / sums.w;
                            let rho = (pw / ((gas.gamma - 1.0) * u.max(f64::MIN_POSITIVE)))
                                .max(f64::MIN_POSITIVE);
                            let (_, c) = gas.pressure_and_sound_speed(rho, u);
                            (pw, rho, c, u, v_wall)
                        } else {
                            (0.0, pr.rho[w], 0.0, 0.0, v_wall)
                        }
                    }
                }
            })
            .collect();
        for (k, (pw, rho, c, u, v_wall)) in states.into_iter().enumerate() {
            let w = block + k;
            p.p[w] = pw;
            p.rho[w] = rho;
            p.c[w] = c;
            if has_u {
                p.u[w] = u;
            }
            p.v_wall[w - n] = v_wall;
        }
    }
}
