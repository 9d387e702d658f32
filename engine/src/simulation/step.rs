//! One step: the integrator, the periodic re-initialisation of a continuity density, and the
//! end-of-step pass (checks, the next step's limit, the diagnostics).

use rayon::prelude::*;
use std::time::Instant;

use crate::cancel::Cancel;
use crate::config::DensityMethod;
use crate::density;
use crate::diagnostics::{self, Diagnostics};
use crate::error::EngineError;
use crate::integrator::{self, Integrated};
use crate::stability;
use crate::timestep;
use crate::timing::add_since;
use crate::walls;

use super::Simulation;

impl<const D: usize> Simulation<D> {
    /// Advances one step and returns its diagnostics.
    pub fn step(&mut self) -> Result<Diagnostics, EngineError> {
        self.step_cancellable(Cancel::NEVER)
    }

    /// [`Self::step`], polling `cancel` between the passes of the step and inside its long
    /// ones: [`EngineError::Cancelled`] names the last completed step, and the state is then
    /// half-advanced (not to be stepped again).
    pub fn step_cancellable(&mut self, cancel: Cancel<'_>) -> Result<Diagnostics, EngineError> {
        cancel.check(self.step)?;
        let time = self.cfg.numerics.time;
        if self.step >= time.max_steps {
            return Err(EngineError::StepLimit {
                max_steps: time.max_steps,
                t: self.t,
                end: time.end,
            });
        }
        let next = self.next;
        if next.dt.is_nan() || next.dt < time.dt_min {
            return Err(EngineError::TimestepCollapse {
                step: self.step + 1,
                dt: next.dt,
                floor: time.dt_min,
                particle: next.particle,
                limiter: next.limiter,
            });
        }
        if let Some(dt) = time.fixed_dt {
            stability::check_fixed_step(&self.p, dt, self.step + 1)?;
        }
        let remaining = time.end - self.t;
        // Avoid a sliver of a last step: stretch or split the final two evenly (keep in step
        // with `next_step_lands_on_end`).
        let dt = if next.dt >= remaining {
            remaining
        } else if next.dt > 0.5 * remaining {
            0.5 * remaining
        } else {
            next.dt
        };
        let started = Instant::now();
        let before = self.timing;
        let scheme = self.cfg.numerics.integrator;
        integrator::advance(self, scheme, dt, cancel)?;
        cancel.check(self.step)?;
        self.step += 1;
        self.t = if dt == remaining {
            time.end
        } else {
            self.t + dt
        };
        self.last_dt = dt;
        // The walls at the step's end (a frame, the Shepard pass below and the next step's
        // start see them there).
        self.place_walls(0.0);
        if let (DensityMethod::Continuity, Some(k)) =
            (self.cfg.numerics.density, self.cfg.numerics.shepard_every)
        {
            if self.step.is_multiple_of(u64::from(k.max(1))) {
                self.update_density(cancel)?;
                self.apply_eos();
                if self.p.n_wall > 0 {
                    // Wall densities enter the Shepard sums: bring them up to date first.
                    self.with_force_velocities(None, |s, vel| {
                        let grid = s.grid.as_ref().expect("grid built by update_density");
                        let t = Instant::now();
                        walls::update(&mut s.p, vel, grid, s.cfg.numerics.kernel, &s.cfg.terms);
                        add_since(&mut s.timing.walls, t);
                    });
                }
                let t = Instant::now();
                self.p.refresh_ghosts();
                add_since(&mut self.timing.neighbour_search, t);
                let t = Instant::now();
                let grid = self.grid.as_ref().expect("grid built by update_density");
                density::shepard_reinit(&mut self.p, grid, self.cfg.numerics.kernel);
                add_since(&mut self.timing.density, t);
            }
        }
        cancel.check(self.step - 1)?;
        let t = Instant::now();
        let diagnostics = self.end_of_step()?;
        add_since(&mut self.timing.diagnostics, t);
        diagnostics::check_finite(&diagnostics)?;
        // Integration is the rest of the step: what the other phases did not account for.
        let inner = self.timing.since(&before).total();
        self.timing.integration += started.elapsed().saturating_sub(inner);
        self.timing.steps += 1;
        if let Some(watch) = &self.energy_watch {
            watch.check(&diagnostics)?;
        }
        Ok(diagnostics)
    }

    /// Whether the next step's dt is set by the end time rather than by its limit: the last
    /// two steps are stretched or split evenly to land on it.
    pub fn next_step_lands_on_end(&self) -> bool {
        self.next.dt > 0.5 * (self.cfg.numerics.time.end - self.t)
    }

    /// Recomputes density, pressure and sound speed at the current positions, for output at the
    /// end of a step (the integrators leave the half-step densities otherwise).
    pub fn refresh_state(&mut self) -> Result<(), EngineError> {
        self.refresh_state_cancellable(Cancel::NEVER)
    }

    /// [`Self::refresh_state`], polling `cancel` inside the density pass.
    pub fn refresh_state_cancellable(&mut self, cancel: Cancel<'_>) -> Result<(), EngineError> {
        if self.cfg.numerics.density != DensityMethod::Continuity {
            self.update_density(cancel)?;
        }
        self.apply_eos();
        Ok(())
    }

    /// The checks of [`Self::check`], the next step's limit and the diagnostics, in one pass
    /// over the particles: each chunk runs the three serial loops back to back, so that the
    /// second and third read it from cache. Chunks are those of each alone, combined in the
    /// same order: the same results for any thread count.
    fn end_of_step(&mut self) -> Result<Diagnostics, EngineError> {
        const CHUNK: usize = 1024;
        const _: () = assert!(CHUNK == timestep::CHUNK && CHUNK == diagnostics::SUM_CHUNK);
        let n = self.p.n_real;
        let (p, cfg) = (&self.p, &self.cfg);
        let fixed = cfg.numerics.time.fixed_dt.is_some();
        let chunks: Vec<_> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let range = c * CHUNK..((c + 1) * CHUNK).min(n);
                let checked = self.check_range(range.clone());
                let limit = (!fixed && checked.is_ok())
                    .then(|| timestep::tightest(p, &cfg.numerics.time, &cfg.terms, range.clone()));
                let sums = checked.is_ok().then(|| {
                    let gravity = cfg.terms.gravity.map(|g| g.vector::<D>());
                    diagnostics::sums(p, &cfg.terms.eos, gravity.as_ref(), range)
                });
                (checked, limit, sums)
            })
            .collect();
        let mut limit = timestep::UNLIMITED;
        let mut sums = diagnostics::Sums::default();
        for (checked, l, s) in chunks {
            checked?;
            if let Some(l) = l {
                limit = timestep::tighter(limit, l);
            }
            if let Some(s) = s {
                sums = sums.add(s);
            }
        }
        self.next = if fixed {
            timestep::next(&self.p, &self.cfg.numerics.time, &self.cfg.terms)
        } else {
            limit
        };
        Ok(diagnostics::from_sums(
            &sums,
            n,
            self.step,
            self.t,
            self.last_dt,
        ))
    }
}
