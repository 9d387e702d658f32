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
//! Moving walls are placed at the time of each force evaluation (t + Δt/2 in the first, t + Δt
//! in the second) and, by the step, at its end.
//!
//! Every value with a rate of the pair loop ([`Particles::rated`]: u, a continuity density,
//! EDAC's pressure, the switches' α and α_u) is advanced like u, and a bounded one (a switch's
//! coefficient) kept within its bounds after each update. Particles drift with `v` plus the
//! terms' corrections of it (XSPH, the transport velocity: `TermStates::correct_drift`).

use rayon::prelude::*;

use crate::boundary::Domain;
use crate::cancel::Cancel;
use crate::config::Integrator;
use crate::error::EngineError;
use crate::particles::{Particles, Vector, PAR_MIN_LEN};

/// What the integrators need of a simulation.
pub(crate) trait Integrated<const D: usize> {
    /// The particles and the domain that confines them.
    fn state(&mut self) -> (&mut Particles<D>, &Domain<D>);

    /// Densities, pressures and the rates of the pair loop at the current positions, with the
    /// fluid's velocities predicted as `v + predict · a`; `cancel` is polled inside the
    /// passes and after each.
    fn evaluate(&mut self, predict: f64, cancel: Cancel<'_>) -> Result<(), EngineError>;

    /// Places the moving walls (if any) at `after` past the start of the step.
    fn place_walls(&mut self, after: f64);
}

/// Advances `sim` by `dt` with `integrator`.
pub(crate) fn advance<const D: usize>(
    sim: &mut impl Integrated<D>,
    integrator: Integrator,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    match integrator {
        Integrator::VerletDkd => drift_kick_drift(sim, dt, cancel),
        Integrator::LeapfrogKdk => kick_drift_kick(sim, dt, cancel),
    }
}

/// Moves the fluid particles by `dt` of a step `dt_step` long, with the terms' corrections of
/// their velocities (XSPH's smoothing, the transport velocity's `dt_step/2 · â`).
fn drift<const D: usize>(sim: &mut impl Integrated<D>, dt: f64, dt_step: f64) {
    let (p, domain) = sim.state();
    p.states.before_drift(dt_step);
    let n = p.n_real;
    let states = &p.states;
    p.x[..n]
        .par_iter_mut()
        .zip(p.v[..n].par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (x, v))| {
            let mut v_drift = *v;
            states.correct_drift(i, &mut v_drift);
            *x += dt * v_drift;
            domain.confine(x, v);
        });
}

/// `x += dt · v` for particles whose drift velocity is `v`, kept in the domain.
#[inline]
fn drift_plain<const D: usize>(
    x: &mut [Vector<D>],
    v: &mut [Vector<D>],
    dt: f64,
    domain: &Domain<D>,
) {
    for (x, v) in x.iter_mut().zip(v.iter_mut()) {
        let v_drift = *v;
        *x += dt * v_drift;
        domain.confine(x, v);
    }
}

/// `to`, kept within a rated quantity's `bounds`.
#[inline]
fn bounded(to: f64, bounds: Option<(f64, f64)>) -> f64 {
    match bounds {
        Some((lo, hi)) => to.clamp(lo, hi),
        None => to,
    }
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

/// The current values of every rated quantity, in the order of [`Particles::rated`].
fn snapshot<const D: usize>(p: &mut Particles<D>) -> Vec<Vec<f64>> {
    p.rated().into_iter().map(|r| r.value.to_vec()).collect()
}

/// `s += dt · ds/dt` for every rated quantity, from `base` (the current values when `None`),
/// then kept within its bounds.
fn kick_rated<const D: usize>(p: &mut Particles<D>, base: Option<&[Vec<f64>]>, dt: f64) {
    for (k, rated) in p.rated().into_iter().enumerate() {
        let base = base.map(|b| &b[k][..]);
        let bounds = rated.bounds;
        rated
            .value
            .par_iter_mut()
            .zip(rated.rate.par_iter())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (s, r))| {
                let from = base.map_or(*s, |b| b[i]);
                *s = bounded(from + dt * r, bounds);
            });
    }
}

fn drift_kick_drift<const D: usize>(
    sim: &mut impl Integrated<D>,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    let half = 0.5 * dt;
    let rated0 = drift_then_predict(sim, half, dt);
    sim.place_walls(half);
    sim.evaluate(half, cancel)?;
    kick_then_drift(sim, dt, &rated0, half);
    Ok(())
}

/// The start of a drift–kick–drift step: [`drift`] by `half`, then the rated quantities'
/// [`snapshot`] (returned) and [`kick_rated`] by `half`; in one pass when no term corrects
/// the drift velocity, as in [`kick_then_drift`].
fn drift_then_predict<const D: usize>(
    sim: &mut impl Integrated<D>,
    half: f64,
    dt: f64,
) -> Vec<Vec<f64>> {
    let p = sim.state().0;
    if p.states.corrects_drift() {
        drift(sim, half, dt);
        let p = sim.state().0;
        let rated0 = snapshot(p);
        kick_rated(p, None, half);
        return rated0;
    }
    let (p, domain) = sim.state();
    p.states.before_drift(dt);
    let n = p.n_real;
    let (mut x, mut v) = (std::mem::take(&mut p.x), std::mem::take(&mut p.v));
    let rated = p.rated();
    let mut rated0: Vec<Vec<f64>> = rated.iter().map(|r| vec![0.0; r.value.len()]).collect();
    {
        let mut runs: Vec<Run<'_, D, &mut [f64]>> = x[..n]
            .chunks_mut(PAR_MIN_LEN)
            .zip(v[..n].chunks_mut(PAR_MIN_LEN))
            .map(|(x, v)| Run {
                x,
                v,
                a: &[],
                rated: Vec::with_capacity(rated.len()),
            })
            .collect();
        for (r, copy) in rated.into_iter().zip(rated0.iter_mut()) {
            debug_assert!(r.value.len() <= n, "a rated quantity beyond the fluid");
            let chunks = r
                .value
                .chunks_mut(PAR_MIN_LEN)
                .zip(r.rate.chunks(PAR_MIN_LEN))
                .zip(copy.chunks_mut(PAR_MIN_LEN));
            for (run, ((value, rate), copy)) in runs.iter_mut().zip(chunks) {
                run.rated.push((value, rate, copy, r.bounds));
            }
        }
        runs.into_par_iter().for_each(|run| {
            drift_plain(run.x, run.v, half, domain);
            for (value, rate, copy, bounds) in run.rated {
                copy.copy_from_slice(value);
                for (s, r) in value.iter_mut().zip(rate) {
                    *s = bounded(*s + half * r, bounds);
                }
            }
        });
    }
    let p = sim.state().0;
    (p.x, p.v) = (x, v);
    rated0
}

/// The end of a drift–kick–drift step: [`kick`] by `dt`, [`kick_rated`] from `base` by `dt`,
/// then [`drift`] by `half`. When no term corrects the drift velocity (neither XSPH nor the
/// transport velocity) they run as one pass over runs of particles: the same operations per
/// particle in the same order, so the same bits, with one fork and join instead of three, and
/// each particle's values touched by one thread while they are in its cache.
fn kick_then_drift<const D: usize>(
    sim: &mut impl Integrated<D>,
    dt: f64,
    base: &[Vec<f64>],
    half: f64,
) {
    let (p, domain) = sim.state();
    if p.states.corrects_drift() {
        kick(p, dt);
        kick_rated(p, Some(base), dt);
        drift(sim, half, dt);
        return;
    }
    p.states.before_drift(dt);
    let n = p.n_real;
    // x and v out of the particles while `rated` borrows the rest.
    let (mut x, mut v) = (std::mem::take(&mut p.x), std::mem::take(&mut p.v));
    let a = std::mem::take(&mut p.a);
    {
        let rated = p.rated();
        let mut runs: Vec<Run<'_, D, &[f64]>> = x[..n]
            .chunks_mut(PAR_MIN_LEN)
            .zip(v[..n].chunks_mut(PAR_MIN_LEN))
            .zip(a[..n].chunks(PAR_MIN_LEN))
            .map(|((x, v), a)| Run {
                x,
                v,
                a,
                rated: Vec::with_capacity(rated.len()),
            })
            .collect();
        for (k, r) in rated.into_iter().enumerate() {
            debug_assert!(r.value.len() <= n, "a rated quantity beyond the fluid");
            let chunks = r
                .value
                .chunks_mut(PAR_MIN_LEN)
                .zip(r.rate.chunks(PAR_MIN_LEN))
                .zip(base[k].chunks(PAR_MIN_LEN));
            for (run, ((value, rate), base)) in runs.iter_mut().zip(chunks) {
                run.rated.push((value, rate, base, r.bounds));
            }
        }
        runs.into_par_iter().for_each(|run| {
            for (v, a) in run.v.iter_mut().zip(run.a) {
                *v += dt * a;
            }
            for (value, rate, base, bounds) in run.rated {
                for ((s, r), b) in value.iter_mut().zip(rate).zip(base) {
                    *s = bounded(b + dt * r, bounds);
                }
            }
            drift_plain(run.x, run.v, half, domain);
        });
    }
    (p.x, p.v, p.a) = (x, v, a);
}

/// A run of fluid particles of the fused passes: their positions, velocities and
/// accelerations (empty at a step's start), and each rated quantity's values, rates, start of
/// step `S` (read at the end, written at the start) and bounds.
struct Run<'a, const D: usize, S> {
    x: &'a mut [Vector<D>],
    v: &'a mut [Vector<D>],
    a: &'a [Vector<D>],
    #[allow(clippy::type_complexity)]
    rated: Vec<(&'a mut [f64], &'a [f64], S, Option<(f64, f64)>)>,
}

fn kick_drift_kick<const D: usize>(
    sim: &mut impl Integrated<D>,
    dt: f64,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
    let half = 0.5 * dt;
    let p = sim.state().0;
    kick(p, half);
    kick_rated(p, None, half);
    drift(sim, dt, dt);
    sim.place_walls(dt);
    let p = sim.state().0;
    let rated_half = snapshot(p);
    // Predictors at the end of the step for the force evaluation.
    kick_rated(p, None, half);
    sim.evaluate(half, cancel)?;
    let p = sim.state().0;
    kick(p, half);
    kick_rated(p, Some(&rated_half), half);
    Ok(())
}
