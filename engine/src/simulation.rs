//! One simulation in `D` dimensions: the state, and the evaluation of densities and forces that
//! the integrators call. The engine does no I/O and is deterministic for any thread count.

use rayon::prelude::*;

use crate::boundary::Boundary;
use crate::cancel::Cancel;
use crate::config::{Config, DensityMethod, SmoothingLength};
use crate::density::{self, DensityPass};
use crate::diagnostics::{self, Diagnostics};
use crate::error::EngineError;
use crate::forces;
use crate::integrator;
use crate::neighbours::CellGrid;
use crate::particles::{Particles, Vector, PAR_MIN_LEN};
use crate::physics::Eos;
use crate::stability::{self, EnergyWatch};
use crate::timestep::{self, StepLimit};
use crate::timing::{add_since, PhaseTimes};
use crate::walls;
use std::time::Instant;

/// The initial thermodynamic state of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialThermo {
    /// The pressure is honoured exactly at t = 0: u is set from it and the summed density.
    Pressure(f64),
    InternalEnergy(f64),
    /// A liquid: the pressure follows from the density (Tait).
    Density,
}

/// Initial fluid and wall particles.
#[derive(Debug, Clone, Default)]
pub struct InitialParticles<const D: usize> {
    pub x: Vec<Vector<D>>,
    pub v: Vec<Vector<D>>,
    pub m: Vec<f64>,
    /// The nominal density, which sets the initial h (and ρ with the continuity equation).
    pub rho: Vec<f64>,
    pub thermo: Vec<InitialThermo>,
    /// Wall particles: fixed positions, prescribed velocities (a moving wall slides along
    /// itself), mass and nominal density.
    pub wall_x: Vec<Vector<D>>,
    pub wall_v: Vec<Vector<D>>,
    pub wall_m: Vec<f64>,
    pub wall_rho: Vec<f64>,
}

/// `a` then `b` in one allocation of exactly their length; both inputs are freed.
fn joined<T: Clone>(a: Vec<T>, b: Vec<T>) -> Vec<T> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    out.extend_from_slice(&a);
    drop(a);
    out.extend_from_slice(&b);
    out
}

/// Margin of the neighbour grid over the current largest support, so h can grow during the
/// Newton–Raphson iteration without a rebuild.
const GRID_MARGIN: f64 = 1.25;

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Simulation<const D: usize> {
    pub(crate) cfg: Config<D>,
    pub(crate) p: Particles<D>,
    pub(crate) grid: Option<CellGrid<D>>,
    pub(crate) step: u64,
    pub(crate) t: f64,
    pub(crate) last_dt: f64,
    pub(crate) next: StepLimit,
    /// Width of the wall ghost band of the current grid: the largest support it serves.
    pub(crate) band: f64,
    /// The initial energy, when the scene conserves it (`stability.rs`).
    pub(crate) energy_watch: Option<EnergyWatch>,
    pub(crate) timing: PhaseTimes,
}

impl<const D: usize> Simulation<D> {
    /// Sets up the particles, computes the initial densities, pressures and forces.
    pub fn new(cfg: Config<D>, init: InitialParticles<D>) -> Result<Self, EngineError> {
        Self::new_cancellable(cfg, init, Cancel::NEVER)
    }

    /// [`Self::new`], polling `cancel` between the passes of the set-up and inside its long
    /// ones ([`EngineError::Cancelled`] at step 0).
    pub fn new_cancellable(
        cfg: Config<D>,
        init: InitialParticles<D>,
        cancel: Cancel<'_>,
    ) -> Result<Self, EngineError> {
        let n = init.x.len();
        if n == 0 {
            return Err(EngineError::InvalidScene("no particles".into()));
        }
        if [
            init.v.len(),
            init.m.len(),
            init.rho.len(),
            init.thermo.len(),
        ]
        .iter()
        .any(|&l| l != n)
        {
            return Err(EngineError::InvalidScene(
                "particle arrays differ in length".into(),
            ));
        }
        let nw = init.wall_x.len();
        if [init.wall_v.len(), init.wall_m.len(), init.wall_rho.len()]
            .iter()
            .any(|&l| l != nw)
        {
            return Err(EngineError::InvalidScene(
                "wall arrays differ in length".into(),
            ));
        }
        cancel.check(0)?;
        if let Some((a, b)) = first_coincident(&init.x) {
            return Err(EngineError::InvalidScene(format!(
                "particles {a} and {b} coincide at {:?}: a pair at zero distance has no \
                 direction for its pressure force, so the two would never separate",
                init.x[a].as_slice()
            )));
        }
        cancel.check(0)?;
        let d = D as f64;
        // Moved apart so that each input is freed as soon as it is joined: at 1e6 particles the
        // set-up, not the stepping, otherwise sets the peak memory.
        let InitialParticles {
            x,
            v,
            m,
            rho,
            thermo,
            wall_x,
            wall_v,
            wall_m,
            wall_rho,
        } = init;
        let v_wall = if nw > 0 { wall_v.clone() } else { Vec::new() };
        let (x, v, m, rho) = (
            joined(x, wall_x),
            joined(v, wall_v),
            joined(m, wall_m),
            joined(rho, wall_rho),
        );
        let total = n + nw;
        let h: Vec<f64> = (0..total)
            .map(|i| cfg.numerics.eta * (m[i] / rho[i]).powf(1.0 / d))
            .collect();
        let adaptive = matches!(cfg.numerics.smoothing, SmoothingLength::Adaptive { .. });
        let continuity = cfg.numerics.density == DensityMethod::Continuity;
        let energy = cfg.terms.eos.has_energy_equation();
        let mut p = Particles {
            n_real: n,
            n_wall: nw,
            x,
            v,
            a: vec![Vector::zeros(); n],
            m,
            rho,
            p: vec![0.0; total],
            c: vec![0.0; total],
            u: if energy { vec![0.0; total] } else { Vec::new() },
            du: if energy { vec![0.0; n] } else { Vec::new() },
            h,
            omega: if adaptive && !continuity {
                vec![1.0; total]
            } else {
                Vec::new()
            },
            drho: if continuity { vec![0.0; n] } else { Vec::new() },
            neighbours: vec![0; n],
            v_sig: vec![0.0; n],
            ghost_of: Vec::new(),
            v_wall,
            xsph: if cfg.terms.xsph.is_some() {
                vec![Vector::zeros(); n]
            } else {
                Vec::new()
            },
            alpha: match cfg.terms.viscosity_switch {
                Some(s) => vec![s.alpha_max; total],
                None => Vec::new(),
            },
            dalpha: if cfg.terms.viscosity_switch.is_some() {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            alpha_u: match cfg.terms.conductivity_switch {
                Some(s) => vec![s.alpha_max; total],
                None => Vec::new(),
            },
            dalpha_u: if cfg.terms.conductivity_switch.is_some() {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            a_transport: if cfg.terms.transport.is_some() {
                vec![Vector::zeros(); n]
            } else {
                Vec::new()
            },
            v_shift: if cfg.terms.transport.is_some() {
                vec![Vector::zeros(); n]
            } else {
                Vec::new()
            },
            dp: if cfg.terms.edac.is_some() {
                vec![0.0; n]
            } else {
                Vec::new()
            },
        };
        // EDAC's pressure is a state: from the initial pressure, or the EOS at the nominal density.
        if cfg.terms.edac.is_some() {
            for (i, th) in thermo.iter().enumerate() {
                p.p[i] = match *th {
                    InitialThermo::Pressure(p0) => p0,
                    _ => cfg.terms.eos.pressure_and_sound_speed(p.rho[i], 0.0).0,
                };
            }
        }
        for i in 0..n {
            let (mut x, mut v) = (p.x[i], p.v[i]);
            cfg.domain.confine(&mut x, &mut v);
            p.x[i] = x;
            p.v[i] = v;
            if let (InitialThermo::InternalEnergy(u), true) = (thermo[i], energy) {
                p.u[i] = u;
            }
        }
        let mut sim = Simulation {
            cfg,
            p,
            grid: None,
            step: 0,
            t: 0.0,
            last_dt: 0.0,
            next: StepLimit {
                dt: 0.0,
                particle: 0,
                limiter: "cfl",
            },
            band: 0.0,
            energy_watch: None,
            timing: PhaseTimes::default(),
        };
        cancel.check(0)?;
        sim.update_density(cancel)?;
        if let Eos::IdealGas(gas) = sim.cfg.terms.eos {
            for (i, th) in thermo.iter().enumerate() {
                if let InitialThermo::Pressure(p0) = *th {
                    sim.p.u[i] = gas.internal_energy(sim.p.rho[i], p0);
                }
            }
        }
        drop(thermo);
        let vel = sim.velocities_with_ghosts(None);
        sim.update_forces(&vel, cancel);
        cancel.check(0)?;
        sim.check()?;
        sim.next = timestep::next(&sim.p, &sim.cfg.numerics.time, &sim.cfg.terms);
        let first = sim.diagnostics();
        diagnostics::check_finite(&first)?;
        sim.energy_watch = EnergyWatch::new(&sim.cfg, sim.p.n_wall, first.total_energy);
        Ok(sim)
    }

    pub fn config(&self) -> &Config<D> {
        &self.cfg
    }

    /// The particle state; fluid particles are `0..n_real`, then ghosts.
    pub fn particles(&self) -> &Particles<D> {
        &self.p
    }

    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Wall time per phase and the pair count, accumulated since the simulation was built.
    pub fn phase_times(&self) -> &PhaseTimes {
        &self.timing
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    /// True once the end time is reached.
    pub fn finished(&self) -> bool {
        self.t >= self.cfg.numerics.time.end * (1.0 - 1e-12)
    }

    /// The diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        diagnostics::measure(
            &self.p,
            &self.cfg.terms.eos,
            self.cfg.terms.gravity.map(|g| g.vector::<D>()).as_ref(),
            self.step,
            self.t,
            self.last_dt,
        )
    }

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
        // Avoid a sliver of a last step: stretch or split the final two evenly.
        let dt = if next.dt >= remaining {
            remaining
        } else if next.dt > 0.5 * remaining {
            0.5 * remaining
        } else {
            next.dt
        };
        let started = Instant::now();
        let before = self.timing;
        integrator::advance(self, dt, cancel)?;
        cancel.check(self.step)?;
        self.step += 1;
        self.t = if dt == remaining {
            time.end
        } else {
            self.t + dt
        };
        self.last_dt = dt;
        if let (DensityMethod::Continuity, Some(k)) =
            (self.cfg.numerics.density, self.cfg.numerics.shepard_every)
        {
            if self.step.is_multiple_of(u64::from(k.max(1))) {
                self.update_density(cancel)?;
                self.apply_eos();
                if self.p.n_wall > 0 {
                    // Wall densities enter the Shepard sums: bring them up to date first.
                    let vel = self.velocities_with_ghosts(None);
                    let grid = self.grid.as_ref().expect("grid built by update_density");
                    let t = Instant::now();
                    walls::update(
                        &mut self.p,
                        &vel,
                        grid,
                        self.cfg.numerics.kernel,
                        &self.cfg.terms,
                    );
                    add_since(&mut self.timing.walls, t);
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
        self.grid = Some(CellGrid::build_with_h(
            &self.p.x,
            Some(&self.p.h),
            lo,
            hi,
            domain.periodic(),
            zeta * h_min,
        ));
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
        let eos = self.cfg.terms.eos;
        let n = self.p.n_real;
        let Particles { p, c, rho, u, .. } = &mut self.p;
        let u: &[f64] = u;
        p[..n]
            .par_iter_mut()
            .zip(c[..n].par_iter_mut())
            .zip(rho[..n].par_iter())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, ((p, c), &rho))| {
                let u = if u.is_empty() { 0.0 } else { u[i] };
                (*p, *c) = eos.pressure_and_sound_speed(rho, u);
            });
        add_since(&mut self.timing.density, started);
    }

    /// The velocities of every particle for a force evaluation: the fluid's `v`, or with
    /// `predict = Some(dt)` the predictor `v + dt a`, then the walls' prescribed velocities and
    /// the mirrored velocities of the current ghosts.
    pub(crate) fn velocities_with_ghosts(&self, predict: Option<f64>) -> Vec<Vector<D>> {
        let p = &self.p;
        let (n, persistent) = (p.n_real, p.n_persistent());
        let mut vel: Vec<Vector<D>> = (0..persistent)
            .into_par_iter()
            .with_min_len(PAR_MIN_LEN)
            .map(|i| match predict {
                Some(dt) if i < n => p.v[i] + dt * p.a[i],
                _ => p.v[i],
            })
            .collect();
        vel.resize(p.len(), Vector::zeros());
        self.cfg.domain.mirror_velocities(p, &mut vel);
        vel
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
            cancel,
        );
        add_since(&mut self.timing.forces, t);
        let n = self.p.n_real;
        let within: u64 = self.p.neighbours[..n].iter().map(|&k| u64::from(k)).sum();
        // Each particle counts itself among its neighbours.
        self.timing.pairs += within.saturating_sub(n as u64);
        self.timing.force_evaluations += 1;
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

    /// Fails on the first non-finite or non-physical value of a fluid particle.
    fn check(&self) -> Result<(), EngineError> {
        // The first failing particle of each fixed chunk, in parallel, then of the first
        // failing chunk: the particle a serial scan would name.
        const CHUNK: usize = 1024;
        let n = self.p.n_real;
        (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| self.check_range(c * CHUNK..((c + 1) * CHUNK).min(n)))
            .collect::<Vec<_>>()
            .into_iter()
            .collect()
    }

    /// [`Self::check`] over the fluid particles in `range`.
    #[inline(never)]
    fn check_range(&self, range: std::ops::Range<usize>) -> Result<(), EngineError> {
        let p = &self.p;
        let step = self.step;
        let bad = |particle, quantity, value| EngineError::NonFinite {
            step,
            particle,
            quantity,
            value,
        };
        for i in range {
            for k in 0..D {
                if !p.x[i][k].is_finite() {
                    return Err(bad(i, "position", p.x[i][k]));
                }
                if !p.v[i][k].is_finite() {
                    return Err(bad(i, "velocity", p.v[i][k]));
                }
                if !p.a[i][k].is_finite() {
                    return Err(bad(i, "acceleration", p.a[i][k]));
                }
            }
            let u = p.u.get(i).copied().unwrap_or(0.0);
            for (q, v) in [
                ("density", p.rho[i]),
                ("internal energy", u),
                ("smoothing length", p.h[i]),
                ("pressure", p.p[i]),
            ] {
                if !v.is_finite() {
                    return Err(bad(i, q, v));
                }
            }
            if p.rho[i] <= 0.0 {
                return Err(EngineError::Unphysical {
                    step,
                    particle: i,
                    quantity: "density",
                    value: p.rho[i],
                });
            }
            if u < 0.0 {
                return Err(EngineError::Unphysical {
                    step,
                    particle: i,
                    quantity: "internal energy",
                    value: u,
                });
            }
            let dom = &self.cfg.domain;
            for k in 0..D {
                let open = matches!(dom.boundaries[k], Boundary::Solid | Boundary::None);
                if open && (p.x[i][k] < dom.min[k] || p.x[i][k] > dom.max[k]) {
                    let how = match dom.boundaries[k] {
                        Boundary::Solid => "it crossed the wall particles",
                        _ => {
                            "the axis is open (\"none\"): nothing holds the fluid there but \
                             wall blocks"
                        }
                    };
                    return Err(EngineError::Leak {
                        step,
                        particle: i,
                        axis: k,
                        how,
                        position: p.x[i][k],
                    });
                }
            }
        }
        Ok(())
    }
}

/// The first pair of fluid particles at identical positions, if any (sorted once: O(N log N)).
fn first_coincident<const D: usize>(x: &[Vector<D>]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| {
        (0..D)
            .map(|k| x[a][k].total_cmp(&x[b][k]))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    order.windows(2).find_map(|w| {
        let (a, b) = (w[0].min(w[1]), w[0].max(w[1]));
        (x[a] == x[b]).then_some((a, b))
    })
}
