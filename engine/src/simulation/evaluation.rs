//! The evaluation the integrators call: ghosts and the neighbour grid, the density and h, the
//! EOS, the wall states and the pair loop, each timed in its phase.

use rayon::prelude::*;
use std::time::Instant;

use crate::boundary::{Boundary, Domain};
use crate::cancel::Cancel;
use crate::config::{DensityMethod, SmoothingLength};
use crate::density::{self, DensityPass};
use crate::error::EngineError;
use crate::forces;
use crate::integrator::Integrated;
use crate::neighbours::CellGrid;
use crate::particles::{Particles, Vector, PAR_MIN_LEN};
use crate::physics::Eos;
use crate::timing::add_since;
use crate::walls;

use super::Simulation;

/// Margin of the neighbour grid over the current largest support, so h can grow during the
/// Newton–Raphson iteration without a rebuild.
const GRID_MARGIN: f64 = 1.25;

impl<const D: usize> Simulation<D> {
    /// Builds ghosts and the grid, then the density and h of every fluid particle.
    pub(crate) fn update_density(&mut self, cancel: Cancel<'_>) -> Result<(), EngineError> {
        let d = D as f64;
        let zeta = self.cfg.numerics.kernel.support();
        if let DensityMethod::Continuity = self.cfg.numerics.density {
            if let SmoothingLength::Adaptive { .. } = self.cfg.numerics.smoothing {
                for i in 0..self.p.n_real {
                    self.p.h[i] =
                        self.cfg.numerics.eta * (self.p.m[i] / self.p.rho[i]).powf(1.0 / d);
                }
            }
            let h_max = self.h_max();
            self.build_grid(zeta * h_max * 1.000001, h_max)?;
            return Ok(());
        }
        let tolerance = match self.cfg.numerics.smoothing {
            SmoothingLength::Adaptive { tolerance } => Some(tolerance),
            SmoothingLength::Fixed => None,
        };
        let mut h_needed = self.h_max();
        let margin = if tolerance.is_some() {
            GRID_MARGIN
        } else {
            1.000001
        };
        let mut h_cap = h_needed * margin;
        for _ in 0..8 {
            self.build_grid(zeta * h_cap, h_needed)?;
            let cap = self.band / zeta;
            let grid = self.grid.take().expect("grid just built");
            let t = Instant::now();
            let pass = density::summation(
                &mut self.p,
                &grid,
                self.cfg.numerics.kernel,
                self.cfg.numerics.eta,
                tolerance,
                cap,
                self.step,
                cancel,
            );
            self.grid = Some(grid);
            add_since(&mut self.timing.density, t);
            match pass? {
                DensityPass::Done => {
                    if let DensityMethod::Summation { shepard: true } = self.cfg.numerics.density {
                        let t = Instant::now();
                        self.p.refresh_ghosts();
                        let grid = self.grid.as_ref().expect("grid");
                        density::shepard(&mut self.p, grid, self.cfg.numerics.kernel);
                        add_since(&mut self.timing.density, t);
                    }
                    return Ok(());
                }
                DensityPass::NeedsWiderGrid { h } => {
                    h_needed = h;
                    h_cap = h * GRID_MARGIN;
                }
            }
        }
        Err(EngineError::SmoothingLength {
            step: self.step,
            particle: 0,
            iterations: 0,
            h: h_cap,
        })
    }

    fn h_max(&self) -> f64 {
        self.p.h[..self.p.n_real]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }

    /// Makes the wall ghosts for a band `radius` wide (the largest support a particle may reach
    /// during this evaluation; it may shrink to half a periodic width as long as the support of
    /// `h_needed` still fits) and the neighbour grid.
    fn build_grid(&mut self, radius: f64, h_needed: f64) -> Result<(), EngineError> {
        let started = Instant::now();
        let domain = &self.cfg.domain;
        let width = domain.width();
        let zeta = self.cfg.numerics.kernel.support();
        let mut radius = radius;
        for k in 0..D {
            if domain.boundaries[k] == Boundary::Periodic && radius > 0.5 * width[k] {
                let support = zeta * h_needed;
                if support > 0.5 * width[k] {
                    return Err(EngineError::PeriodicTooNarrow {
                        step: self.step,
                        axis: k,
                        support,
                        width: width[k],
                    });
                }
                radius = 0.5 * width[k];
            }
        }
        domain.make_ghosts(&mut self.p, radius);
        self.band = radius;
        let (lo, hi) = domain.grid_box(radius);
        // Cells sized for the smallest support; larger supports span several cells.
        let h_min = self.p.h[..self.p.n_real]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let (x, h, periodic, side) = (
            &self.p.x,
            Some(&self.p.h[..]),
            domain.periodic(),
            zeta * h_min,
        );
        match self.grid.as_mut() {
            Some(grid) => grid.rebuild(x, h, lo, hi, periodic, side),
            None => self.grid = Some(CellGrid::build_with_h(x, h, lo, hi, periodic, side)),
        }
        add_since(&mut self.timing.neighbour_search, started);
        Ok(())
    }

    /// Pressure and sound speed of the fluid particles from their density and energy. With EDAC
    /// the pressure is a state of its own and the sound speed is c0.
    pub(crate) fn apply_eos(&mut self) {
        let started = Instant::now();
        if let Some(edac) = self.cfg.terms.edac {
            self.p.c[..self.p.n_real].fill(edac.c0);
            add_since(&mut self.timing.density, started);
            return;
        }
        let n = self.p.n_real;
        let Particles { p, c, rho, u, .. } = &mut self.p;
        let eos_of = eos_of(self.cfg.terms.eos, rho, u);
        p[..n]
            .par_iter_mut()
            .zip(c[..n].par_iter_mut())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (p, c))| (*p, *c) = eos_of(i));
        add_since(&mut self.timing.density, started);
    }

    /// The fluid's pressures as [`Self::apply_eos`] would set them, leaving the state as it
    /// is; `None` with EDAC, whose pressures are its own state and stay as they are.
    pub(crate) fn refreshed_pressures(&self) -> Option<Vec<f64>> {
        if self.cfg.terms.edac.is_some() {
            return None;
        }
        let eos_of = eos_of(self.cfg.terms.eos, &self.p.rho, &self.p.u);
        Some(
            (0..self.p.n_real)
                .into_par_iter()
                .with_min_len(PAR_MIN_LEN)
                .map(|i| eos_of(i).0)
                .collect(),
        )
    }

    /// The velocities of every particle for a force evaluation, as a new array: the fluid's
    /// and walls' `v`, then the mirrored velocities of the current ghosts.
    pub(crate) fn velocities_with_ghosts(&self) -> Vec<Vector<D>> {
        let p = &self.p;
        let mut vel = p.v[..p.n_persistent()].to_vec();
        vel.resize(p.len(), Vector::zeros());
        self.cfg.domain.mirror_velocities(p, &mut vel);
        vel
    }

    /// Runs `f` with the velocities of every particle for a force evaluation: the fluid's `v`,
    /// or with `predict = Some(dt)` the predictor `v + dt a`, then the walls' prescribed
    /// velocities and the mirrored velocities of the current ghosts. They are made in place
    /// of `p.v` (empty meanwhile; `f` reads them from its argument), and the fluid's and the
    /// ghosts' own are put back after: a copy of the fluid's velocities rather than of every
    /// particle's, as the walls are most of a 3D tank. The grid's copy of the positions is
    /// marked stale after `f` ([`CellGrid::mark_positions_stale`]).
    pub(crate) fn with_force_velocities<R>(
        &mut self,
        predict: Option<f64>,
        f: impl FnOnce(&mut Self, &[Vector<D>]) -> R,
    ) -> R {
        let (n, persistent) = (self.p.n_real, self.p.n_persistent());
        let mut vel = std::mem::take(&mut self.p.v);
        let fluid = predict.map(|dt| {
            let kept = vel[..n].to_vec();
            vel[..n]
                .par_iter_mut()
                .zip(self.p.a[..n].par_iter())
                .with_min_len(PAR_MIN_LEN)
                .for_each(|(v, a)| *v += dt * a);
            kept
        });
        let ghosts = vel[persistent..].to_vec();
        self.cfg.domain.mirror_velocities(&self.p, &mut vel);
        let out = f(self, &vel);
        if let Some(grid) = self.grid.as_mut() {
            // The force pass is done: the particles move next, so the copy is stale.
            grid.mark_positions_stale();
        }
        if let Some(kept) = fluid {
            vel[..n].copy_from_slice(&kept);
        }
        vel[persistent..].copy_from_slice(&ghosts);
        self.p.v = vel;
        out
    }

    /// EOS, wall states, ghost refresh and the pair forces with velocities `vel`.
    /// A cancelled evaluation skips the rest of its pair loop: the caller checks `cancel` next.
    pub(crate) fn update_forces(&mut self, vel: &[Vector<D>], cancel: Cancel<'_>) {
        self.apply_eos();
        if self.p.n_wall > 0 {
            let t = Instant::now();
            let grid = self.grid.as_ref().expect("grid built by update_density");
            walls::update(
                &mut self.p,
                vel,
                grid,
                self.cfg.numerics.kernel,
                &self.cfg.terms,
            );
            add_since(&mut self.timing.walls, t);
        }
        let t = Instant::now();
        self.p.refresh_ghosts();
        if let SmoothingLength::Adaptive { .. } = self.cfg.numerics.smoothing {
            // The density pass moved h after the grid was built; a fixed h never moves.
            let grid = self.grid.as_mut().expect("grid built by update_density");
            grid.refresh_h(&self.p.h);
        }
        add_since(&mut self.timing.neighbour_search, t);
        let t = Instant::now();
        let grid = self.grid.as_ref().expect("grid built by update_density");
        forces::compute(
            &mut self.p,
            vel,
            grid,
            self.cfg.numerics.kernel,
            &self.cfg.terms,
            self.cfg.numerics.precision,
            cancel,
        );
        add_since(&mut self.timing.forces, t);
        let n = self.p.n_real;
        let within: u64 = self.p.neighbours[..n].iter().map(|&k| u64::from(k)).sum();
        // Each particle counts itself among its neighbours.
        self.timing.pairs += within.saturating_sub(n as u64);
        self.timing.force_evaluations += 1;
    }
}

impl<const D: usize> Integrated<D> for Simulation<D> {
    fn state(&mut self) -> (&mut Particles<D>, &Domain<D>) {
        (&mut self.p, &self.cfg.domain)
    }

    fn evaluate(&mut self, predict: f64, cancel: Cancel<'_>) -> Result<(), EngineError> {
        self.update_density(cancel)?;
        cancel.check(self.step)?;
        self.with_force_velocities(Some(predict), |s, vel| s.update_forces(vel, cancel));
        cancel.check(self.step)
    }

    fn place_walls(&mut self, after: f64) {
        if let Some(motion) = &self.motion {
            motion.place(&mut self.p, self.t + after);
        }
    }
}

/// The EOS pressure and sound speed of particle i from its ρ (and u, for a gas; `u` is empty
/// for a liquid): the one formula of [`Simulation::apply_eos`] and
/// [`Simulation::refreshed_pressures`].
fn eos_of<'a>(eos: Eos, rho: &'a [f64], u: &'a [f64]) -> impl Fn(usize) -> (f64, f64) + Sync + 'a {
    move |i| eos.pressure_and_sound_speed(rho[i], if u.is_empty() { 0.0 } else { u[i] })
}
