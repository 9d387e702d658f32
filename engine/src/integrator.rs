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
//! A viscosity switch's α is advanced like u, and kept within its bounds after each update.

use crate::config::Integrator;
use crate::error::EngineError;
use crate::particles::Vector;
use crate::simulation::Simulation;

/// Advances `sim` by `dt` with its configured integrator.
pub(crate) fn advance<const D: usize>(sim: &mut Simulation<D>, dt: f64) -> Result<(), EngineError> {
    match sim.cfg.integrator {
        Integrator::VerletDkd => drift_kick_drift(sim, dt),
        Integrator::LeapfrogKdk => kick_drift_kick(sim, dt),
    }
}

fn drift<const D: usize>(sim: &mut Simulation<D>, dt: f64) {
    let eps = sim.cfg.terms.xsph.unwrap_or(0.0);
    let p = &mut sim.p;
    let has_xsph = !p.xsph.is_empty();
    for i in 0..p.n_real {
        let mut v_drift = p.v[i];
        if has_xsph {
            v_drift += eps * p.xsph[i];
        }
        let mut x = p.x[i] + dt * v_drift;
        let mut v = p.v[i];
        sim.cfg.domain.confine(&mut x, &mut v);
        p.x[i] = x;
        p.v[i] = v;
    }
}

/// `α += dt · dα/dt` from `base` (α itself when `None`), clamped to the switch's bounds; a
/// no-op without a switch.
fn advance_alpha<const D: usize>(sim: &mut Simulation<D>, base: Option<&[f64]>, dt: f64) {
    let Some(switch) = sim.cfg.terms.viscosity_switch else {
        return;
    };
    let p = &mut sim.p;
    for i in 0..p.dalpha.len() {
        let from = base.map_or(p.alpha[i], |b| b[i]);
        p.alpha[i] = switch.clamp(from + dt * p.dalpha[i]);
    }
}

fn drift_kick_drift<const D: usize>(sim: &mut Simulation<D>, dt: f64) -> Result<(), EngineError> {
    let n = sim.p.n_real;
    let half = 0.5 * dt;
    drift(sim, half);
    let p = &mut sim.p;
    let nu = p.du.len(); // 0 without an energy equation
    let u0: Vec<f64> = p.u[..nu].to_vec();
    let rho0: Vec<f64> = p.rho[..p.drho.len()].to_vec();
    for i in 0..nu {
        p.u[i] += half * p.du[i];
    }
    for (i, dr) in p.drho.iter().enumerate() {
        p.rho[i] += half * dr;
    }
    let v_pred: Vec<Vector<D>> = (0..n).map(|i| p.v[i] + half * p.a[i]).collect();
    let alpha0: Vec<f64> = p.alpha[..p.dalpha.len()].to_vec();
    advance_alpha(sim, None, half);
    sim.update_density()?;
    let vel = sim.velocities_with_ghosts(&v_pred);
    sim.update_forces(&vel);
    advance_alpha(sim, Some(&alpha0), dt);
    let p = &mut sim.p;
    for i in 0..n {
        p.v[i] += dt * p.a[i];
    }
    for i in 0..nu {
        p.u[i] = u0[i] + dt * p.du[i];
    }
    for (i, r0) in rho0.iter().enumerate() {
        p.rho[i] = r0 + dt * p.drho[i];
    }
    drift(sim, half);
    Ok(())
}

fn kick_drift_kick<const D: usize>(sim: &mut Simulation<D>, dt: f64) -> Result<(), EngineError> {
    let n = sim.p.n_real;
    let half = 0.5 * dt;
    let p = &mut sim.p;
    let nu = p.du.len();
    for i in 0..n {
        p.v[i] += half * p.a[i];
    }
    for i in 0..nu {
        p.u[i] += half * p.du[i];
    }
    for (i, dr) in p.drho.iter().enumerate() {
        p.rho[i] += half * dr;
    }
    advance_alpha(sim, None, half);
    drift(sim, dt);
    let p = &mut sim.p;
    let u_half: Vec<f64> = p.u[..nu].to_vec();
    let rho_half: Vec<f64> = p.rho[..p.drho.len()].to_vec();
    for (i, dr) in p.drho.iter().enumerate() {
        p.rho[i] += half * dr;
    }
    let v_pred: Vec<Vector<D>> = (0..n).map(|i| p.v[i] + half * p.a[i]).collect();
    for i in 0..nu {
        p.u[i] += half * p.du[i];
    }
    let alpha_half: Vec<f64> = sim.p.alpha[..sim.p.dalpha.len()].to_vec();
    advance_alpha(sim, None, half);
    sim.update_density()?;
    let vel = sim.velocities_with_ghosts(&v_pred);
    sim.update_forces(&vel);
    advance_alpha(sim, Some(&alpha_half), half);
    let p = &mut sim.p;
    for i in 0..n {
        p.v[i] += half * p.a[i];
    }
    for i in 0..nu {
        p.u[i] = u_half[i] + half * p.du[i];
    }
    for (i, r) in rho_half.iter().enumerate() {
        p.rho[i] = r + half * p.drho[i];
    }
    Ok(())
}
