//! Time integration, second order and time-reversible for conservative forces.
//!
//! **Velocity Verlet, drift–kick–drift** (the notes' scheme):
//! `r½ = r⁰ + Δt/2 v⁰`, `u½ = u⁰ + Δt/2 u̇⁻½` (and `ρ½` likewise with the continuity equation);
//! density, h and P at `r½`; forces with the velocity predictor `v½ = v⁰ + Δt/2 a⁻½`;
//! `v¹ = v⁰ + Δt a½`, `u¹ = u⁰ + Δt u̇½`, `r¹ = r½ + Δt/2 v¹`.
//!
//! **Leapfrog, kick–drift–kick**: `v½ = v⁰ + Δt/2 a⁰`, `r¹ = r⁰ + Δt v½`; forces at `r¹` with
//! the predictors `v¹* = v½ + Δt/2 a⁰`, `u¹* = u½ + Δt/2 u̇⁰`; `v¹ = v½ + Δt/2 a¹`,
//! `u¹ = u½ + Δt/2 u̇¹`.
//!
//! EDAC's pressure is advanced like u and ρ; the switches' α and α_u are advanced like u, and
//! kept within their bounds after each update.
//! Particles drift with `v`, or with XSPH's or the transport velocity's correction of it.

use rayon::prelude::*;

use crate::cancel::Cancel;
use crate::config::Integrator;
use crate::error::EngineError;
use crate::particles::{Particles, PAR_MIN_LEN};
use crate::simulation::Simulation;

/// Advances `sim` by `dt` with its configured integrator.
/// `cancel` is polled inside the density and force passes and after each.
pub(crate) fn advance<const D: usize>(
    sim: &mut Simulation<D>,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    match sim.cfg.numerics.integrator {
        Integrator::VerletDkd => drift_kick_drift(sim, dt, cancel),
        Integrator::LeapfrogKdk => kick_drift_kick(sim, dt, cancel),
    }
}

/// Moves the fluid particles by `dt` of a step `dt_step` long, with XSPH's smoothed velocity
/// or the transport velocity `v + dt_step/2 · â` when the scene enables them.
fn drift<const D: usize>(sim: &mut Simulation<D>, dt: f64, dt_step: f64) {
    let eps = sim.cfg.terms.xsph.unwrap_or(0.0);
    let domain = &sim.cfg.domain;
    let p = &mut sim.p;
    let n = p.n_real;
    if !p.a_transport.is_empty() {
        p.v_shift
            .par_iter_mut()
            .zip(p.a_transport.par_iter())
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(s, a)| *s = (0.5 * dt_step) * a);
    }
    let (xsph, v_shift) = (&p.xsph, &p.v_shift);
    p.x[..n]
        .par_iter_mut()
        .zip(p.v[..n].par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (x, v))| {
            let mut v_drift = *v;
            if !xsph.is_empty() {
                v_drift += eps * xsph[i];
            }
            if !v_shift.is_empty() {
                v_drift += v_shift[i];
            }
            *x += dt * v_drift;
            domain.confine(x, v);
        });
}

/// `v += dt · a` for every fluid particle.
fn kick<const D: usize>(p: &mut Particles<D>, dt: f64) {
    let n = p.n_real;
    p.v[..n]
        .par_iter_mut()
        .zip(p.a.par_iter())
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(v, a)| *v += dt * a);
}

/// The switches' coefficients α and α_u of the fluid particles (empty without switches).
fn switch_state<const D: usize>(sim: &Simulation<D>) -> [Vec<f64>; 2] {
    let p = &sim.p;
    [
        p.alpha[..p.dalpha.len()].to_vec(),
        p.alpha_u[..p.dalpha_u.len()].to_vec(),
    ]
}

/// `α += dt · dα/dt` (and α_u likewise) from `base` (the current values when `None`), clamped
/// to each switch's bounds; a no-op without switches.
fn advance_switches<const D: usize>(
    sim: &mut Simulation<D>,
    base: Option<&[Vec<f64>; 2]>,
    dt: f64,
) {
    let p = &mut sim.p;
    if let Some(sw) = sim.cfg.terms.viscosity_switch {
        for i in 0..p.dalpha.len() {
            let from = base.map_or(p.alpha[i], |b| b[0][i]);
            p.alpha[i] = sw.clamp(from + dt * p.dalpha[i]);
        }
    }
    if let Some(sw) = sim.cfg.terms.conductivity_switch {
        for i in 0..p.dalpha_u.len() {
            let from = base.map_or(p.alpha_u[i], |b| b[1][i]);
            p.alpha_u[i] = sw.clamp(from + dt * p.dalpha_u[i]);
        }
    }
}

/// The scalar states advanced by their rates like the velocity: u by du/dt (energy equation),
/// ρ by dρ/dt (continuity density), p by dp/dt (EDAC); empty for those a scene lacks.
fn rated_scalars<const D: usize>(p: &mut Particles<D>) -> [(&mut [f64], &[f64]); 3] {
    let (nu, nr, np) = (p.du.len(), p.drho.len(), p.dp.len());
    [
        (&mut p.u[..nu], &p.du),
        (&mut p.rho[..nr], &p.drho),
        (&mut p.p[..np], &p.dp),
    ]
}

fn snapshot_scalars<const D: usize>(p: &mut Particles<D>) -> [Vec<f64>; 3] {
    rated_scalars(p).map(|(s, _)| s.to_vec())
}

/// `s += dt · ds/dt` for every rated scalar, from `base` (the current values when `None`).
fn kick_scalars<const D: usize>(p: &mut Particles<D>, base: Option<&[Vec<f64>; 3]>, dt: f64) {
    for (k, (s, rate)) in rated_scalars(p).into_iter().enumerate() {
        let base = base.map(|b| &b[k][..]);
        s.par_iter_mut()
            .zip(rate.par_iter())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (s, r))| {
                let from = base.map_or(*s, |b| b[i]);
                *s = from + dt * r;
            });
    }
}

fn drift_kick_drift<const D: usize>(
    sim: &mut Simulation<D>,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    let half = 0.5 * dt;
    drift(sim, half, dt);
    let p = &mut sim.p;
    let scalars0 = snapshot_scalars(p);
    kick_scalars(p, None, half);
    let switches0 = switch_state(sim);
    advance_switches(sim, None, half);
    sim.update_density(cancel)?;
    cancel.check(sim.step)?;
    let vel = sim.velocities_with_ghosts(Some(half));
    sim.update_forces(&vel, cancel);
    cancel.check(sim.step)?;
    advance_switches(sim, Some(&switches0), dt);
    kick(&mut sim.p, dt);
    kick_scalars(&mut sim.p, Some(&scalars0), dt);
    drift(sim, half, dt);
    Ok(())
}

fn kick_drift_kick<const D: usize>(
    sim: &mut Simulation<D>,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    let half = 0.5 * dt;
    kick(&mut sim.p, half);
    kick_scalars(&mut sim.p, None, half);
    advance_switches(sim, None, half);
    drift(sim, dt, dt);
    let p = &mut sim.p;
    let scalars_half = snapshot_scalars(p);
    // Predictors at the end of the step for the force evaluation.
    kick_scalars(p, None, half);
    let switches_half = switch_state(sim);
    advance_switches(sim, None, half);
    sim.update_density(cancel)?;
    cancel.check(sim.step)?;
    let vel = sim.velocities_with_ghosts(Some(half));
    sim.update_forces(&vel, cancel);
    cancel.check(sim.step)?;
    advance_switches(sim, Some(&switches_half), half);
    kick(&mut sim.p, half);
    kick_scalars(&mut sim.p, Some(&scalars_half), half);
    Ok(())
}
