//! The initial state of a simulation: the particles joined with the walls, their smoothing
//! lengths, the terms' states, and the first density, force and step-limit evaluation.

use crate::cancel::Cancel;
use crate::config::{Config, DensityMethod, Precision, SmoothingLength};
use crate::diagnostics;
use crate::error::EngineError;
use crate::forces;
use crate::integrator::Integrated;
use crate::particles::{Particles, Vector};
use crate::physics::{Eos, TermStates};
use crate::stability::EnergyWatch;
use crate::timestep::{self, StepLimit};
use crate::timing::PhaseTimes;
use crate::wall_motion::{Motion, WallMotion};

use super::{Simulation, WallBodies};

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
    /// The moving wall blocks: their wall indices (into `wall_x`) and motions.
    pub wall_motions: Vec<(std::ops::Range<usize>, Motion)>,
    /// The body each wall particle belongs to (a force probe's sum): its block's index, or
    /// [`crate::scene::Scene::solid_face_body`] for the layers of a `solid` face. Empty: none.
    pub wall_body: Vec<u32>,
}

/// The body of a wall particle that belongs to none.
pub const NO_BODY: u32 = u32::MAX;

/// `a` then `b` in one allocation of exactly their length; both inputs are freed.
fn joined<T: Clone>(a: Vec<T>, b: Vec<T>) -> Vec<T> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    out.extend_from_slice(&a);
    drop(a);
    out.extend_from_slice(&b);
    out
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
        check_input(&init, cancel)?;
        let motion = WallMotion::new(&init.wall_motions, &init.wall_x);
        let wall_body = WallBodies::new(&init.wall_body, init.wall_x.len());
        let (p, thermo) = initial_particles(&cfg, init);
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
            motion,
            wall_body,
        };
        sim.place_walls(0.0);
        cancel.check(0)?;
        sim.update_density(cancel)?;
        sim.check_precision()?;
        if let Eos::IdealGas(gas) = sim.cfg.terms.eos {
            for (i, th) in thermo.iter().enumerate() {
                if let InitialThermo::Pressure(p0) = *th {
                    sim.p.u[i] = gas.internal_energy(sim.p.rho[i], p0);
                }
            }
        }
        drop(thermo);
        sim.with_force_velocities(None, |s, vel| s.update_forces(vel, cancel));
        cancel.check(0)?;
        sim.check()?;
        sim.next = timestep::next(&sim.p, &sim.cfg.numerics.time, &sim.cfg.terms);
        let first = sim.diagnostics();
        diagnostics::check_finite(&first)?;
        sim.energy_watch = EnergyWatch::new(&sim.cfg, sim.p.n_wall, first.total_energy);
        Ok(sim)
    }

    /// After the state of another case was restored into this one (a branch that changes the
    /// physics or numerics): the densities, forces and step limit at the restored positions
    /// under this case's terms, and the energy watch from the restored energy.
    pub fn reevaluate(&mut self) -> Result<(), EngineError> {
        self.place_walls(0.0);
        self.update_density(Cancel::NEVER)?;
        self.check_precision()?;
        self.with_force_velocities(None, |s, vel| s.update_forces(vel, Cancel::NEVER));
        self.check()?;
        self.next = timestep::next(&self.p, &self.cfg.numerics.time, &self.cfg.terms);
        let now = self.diagnostics();
        diagnostics::check_finite(&now)?;
        self.energy_watch = EnergyWatch::new(&self.cfg, self.p.n_wall, now.total_energy);
        Ok(())
    }
}

impl<const D: usize> Simulation<D> {
    /// Refuses [`Precision::Mixed`] for a scene whose pairs cannot take the plain loop, the one
    /// loop that has it, rather than run it in f64 unasked. Once the grid is built: whether
    /// every particle has one h is known only then.
    fn check_precision(&self) -> Result<(), EngineError> {
        if self.cfg.numerics.precision == Precision::F64 {
            return Ok(());
        }
        let one_h = self.grid.as_ref().is_some_and(|g| g.has_one_h());
        match forces::plain_loop_refusal(&self.cfg.terms, one_h) {
            None => Ok(()),
            Some(why) => Err(EngineError::InvalidScene(format!(
                "sph.precision \"mixed\" computes only the plain pair loop in f32, and this \
                 case has {why}"
            ))),
        }
    }
}

/// Refuses initial particles without fluid, with arrays of different lengths, or with two
/// fluid particles at one position.
fn check_input<const D: usize>(
    init: &InitialParticles<D>,
    cancel: Cancel<'_>,
) -> Result<(), EngineError> {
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
        || !(init.wall_body.is_empty() || init.wall_body.len() == nw)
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
    Ok(())
}

/// The fluid particles joined with the walls, with their smoothing lengths, the arrays the
/// case's numerics use and the terms' states, confined to the domain; and each fluid
/// particle's initial thermodynamic state, which the first density pass completes.
fn initial_particles<const D: usize>(
    cfg: &Config<D>,
    init: InitialParticles<D>,
) -> (Particles<D>, Vec<InitialThermo>) {
    let (n, nw) = (init.x.len(), init.wall_x.len());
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
        wall_motions: _,
        wall_body: _,
    } = init;
    // The walls' no-slip velocity is sized and computed by the wall pass (`walls::update`),
    // which runs before every force evaluation, the first included, and only when read.
    let v_wall = Vec::new();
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
        a_wall: Vec::new(),
        states: TermStates::new(&cfg.terms, n, total),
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
    (p, thermo)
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
