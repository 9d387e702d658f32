//! A dimension-agnostic description of a scene, and [`AnySimulation`], which dispatches once on
//! the dimension to one of the three compiled engines.

use crate::boundary::{Boundary, Domain};
use crate::cancel::Cancel;
use crate::config::{Config, DensityMethod, Integrator, SmoothingLength, TimeControl};
use crate::diagnostics::{pad, Diagnostics};
use crate::error::EngineError;
use crate::kernel::Kernel;
use crate::particles::Vector;
use crate::physics::{
    DeltaSph, Edac, Eos, Morris1997, MorrisMonaghan1997, Price2008, Price2008Switch, Terms,
    TransportVelocity, Viscosity, WallSlip,
};
use crate::reference::{ShearLayers, TaylorGreen};
use crate::simulation::{InitialParticles, InitialThermo, Simulation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a block's particles are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockKind {
    Fluid,
    /// Fixed boundary particles; `velocity` is the wall's (it slides along itself).
    Wall,
}

/// A box filled with a lattice: particles at `min + (i + ½) spacing` for `i < counts` on every
/// axis, each of mass `density · spacing^d`.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeBlock {
    pub min: Vec<f64>,
    pub counts: Vec<usize>,
    pub spacing: f64,
    pub density: f64,
    pub thermo: InitialThermo,
    pub velocity: Vec<f64>,
    pub kind: BlockKind,
    /// A liquid at rest under gravity: the density follows `p = ρ0 |g| (H − z)` through the
    /// Tait EOS, H the block's top against gravity, and each particle's mass is `ρ(z) Δx^d`.
    pub hydrostatic: bool,
    /// Energy added near a point (a point explosion); the block's thermo must be an internal
    /// energy.
    pub energy_injection: Option<EnergyInjection>,
    /// A radial initial velocity, replacing `velocity`.
    pub radial_velocity: Option<RadialVelocity>,
    /// A velocity field replacing `velocity` (fluid blocks).
    pub velocity_field: Option<VelocityField>,
    /// Each particle displaced from its site by a uniform random offset in `[−a/2, a/2]·spacing`
    /// per axis, seeded by the block's index (reproducible).
    pub jitter: Option<f64>,
}

/// `energy` shared among a block's particles within `radius` of `centre` in proportion to their
/// mass: each gains the specific internal energy `energy / M_inside`.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyInjection {
    pub centre: Vec<f64>,
    pub radius: f64,
    pub energy: f64,
}

/// The initial velocity `speed (x − centre)/|x − centre|`, zero at the centre itself.
#[derive(Debug, Clone, PartialEq)]
pub struct RadialVelocity {
    pub centre: Vec<f64>,
    pub speed: f64,
}

/// An initial velocity field over a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocityField {
    /// The Taylor–Green vortex of amplitude U filling a square 2D block (its side is the
    /// period, its lower corner the origin); see [`crate::reference::taylor_green`]. A liquid
    /// starts with the vortex's pressure too (through the Tait density), so that no acoustic
    /// wave is launched at t = 0.
    TaylorGreen { amplitude: f64 },
    /// Two shear layers across a 2D block, seeded with one sinusoidal v_y mode (Kelvin–Helmholtz);
    /// see [`crate::reference::kelvin_helmholtz::ShearLayers`]. The pressure is the block's.
    ShearLayers {
        speed_difference: f64,
        thickness: f64,
        seed_amplitude: f64,
        seed_modes: u32,
    },
}

impl VelocityField {
    /// The vortex of a block with lower corner `min` and side `side`.
    fn vortex<const D: usize>(
        amplitude: f64,
        min: &Vector<D>,
        side: f64,
    ) -> Result<TaylorGreen, EngineError> {
        if D != 2 {
            return Err(EngineError::InvalidScene(
                "the Taylor–Green vortex needs 2 dimensions".into(),
            ));
        }
        Ok(TaylorGreen {
            u0: amplitude,
            reynolds: f64::INFINITY, // t = 0: the decay does not matter
            period: side,
            origin: [min[0], min[1]],
        })
    }

    /// The velocity at `x` in a block with lower corner `min` and extent `size`.
    fn velocity<const D: usize>(
        &self,
        x: &Vector<D>,
        min: &Vector<D>,
        size: &Vector<D>,
    ) -> Result<Vector<D>, EngineError> {
        let v = match *self {
            VelocityField::TaylorGreen { amplitude } => {
                Self::vortex(amplitude, min, size[0])?.velocity([x[0], x[1]], 0.0)
            }
            VelocityField::ShearLayers { .. } => {
                self.shear_layers(min, size)?.velocity([x[0], x[1]])
            }
        };
        Ok(Vector::<D>::from_iterator(v))
    }

    /// The shear layers of a 2D block with lower corner `min` and extent `size`.
    fn shear_layers<const D: usize>(
        &self,
        min: &Vector<D>,
        size: &Vector<D>,
    ) -> Result<ShearLayers, EngineError> {
        let VelocityField::ShearLayers {
            speed_difference,
            thickness,
            seed_amplitude,
            seed_modes,
        } = *self
        else {
            unreachable!("shear_layers of another field")
        };
        if D != 2 {
            return Err(EngineError::InvalidScene(
                "the shear layers need 2 dimensions".into(),
            ));
        }
        Ok(ShearLayers {
            speed_difference,
            thickness,
            seed_amplitude,
            seed_modes,
            origin: [min[0], min[1]],
            size: [size[0], size[1]],
        })
    }

    /// The pressure at `x` that goes with the field in a fluid of density `rho`, relative to
    /// the block's.
    fn pressure<const D: usize>(
        &self,
        x: &Vector<D>,
        min: &Vector<D>,
        side: f64,
        rho: f64,
    ) -> Result<f64, EngineError> {
        match *self {
            VelocityField::TaylorGreen { amplitude } => {
                Ok(Self::vortex(amplitude, min, side)?.pressure(rho, [x[0], x[1]], 0.0))
            }
            // Parallel streams are in equilibrium at uniform pressure.
            VelocityField::ShearLayers { .. } => Ok(0.0),
        }
    }
}

/// Particles made between two polls of the cancellation hook in the set-up loops.
const SETUP_POLL: usize = 4096;

/// Everything needed to start a simulation, with vectors of `dimension` entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub dimension: usize,
    pub domain_min: Vec<f64>,
    pub domain_max: Vec<f64>,
    pub boundaries: Vec<Boundary>,
    pub blocks: Vec<LatticeBlock>,
    pub kernel: Kernel,
    pub eta: f64,
    pub smoothing: SmoothingLength,
    pub density: DensityMethod,
    pub integrator: Integrator,
    pub time: TimeControl,
    pub eos: Eos,
    pub viscosity: Option<Viscosity>,
    /// Per-particle α for `viscosity` (Morris & Monaghan 1997).
    pub viscosity_switch: Option<MorrisMonaghan1997>,
    pub conductivity: Option<Price2008>,
    /// Per-particle α_u for `conductivity` (Price 2008).
    pub conductivity_switch: Option<Price2008Switch>,
    pub gravity: Option<Vec<f64>>,
    pub physical_viscosity: Option<Morris1997>,
    /// δ of the δ-SPH density diffusion.
    pub delta_sph: Option<f64>,
    pub wall_slip: WallSlip,
    pub xsph: Option<f64>,
    pub shepard_every: Option<u32>,
    /// Transport-velocity formulation; its background pressure is not in the EOS.
    pub transport: Option<TransportVelocity>,
    /// EDAC's damping coefficient α: the pressure is evolved by its own equation (tait EOS only).
    pub edac: Option<f64>,
}

fn vector<const D: usize>(v: &[f64], what: &str) -> Result<Vector<D>, EngineError> {
    if v.len() != D {
        return Err(EngineError::InvalidScene(format!(
            "{what} has {} components, expected {D}",
            v.len()
        )));
    }
    Ok(Vector::<D>::from_iterator(v.iter().copied()))
}

impl Scene {
    /// The lattice particles of every block, and the wall layers of `solid` faces.
    pub fn particles<const D: usize>(&self) -> Result<InitialParticles<D>, EngineError> {
        self.particles_cancellable(Cancel::NEVER)
    }

    /// [`Self::particles`], polling `cancel` every [`SETUP_POLL`] particles.
    pub fn particles_cancellable<const D: usize>(
        &self,
        cancel: Cancel<'_>,
    ) -> Result<InitialParticles<D>, EngineError> {
        let mut init = InitialParticles::<D>::default();
        let gravity = match &self.gravity {
            Some(g) => vector::<D>(g, "gravity")?,
            None => Vector::zeros(),
        };
        for (b, block) in self.blocks.iter().enumerate() {
            let min = vector::<D>(&block.min, &format!("block {b} min"))?;
            let vel = vector::<D>(&block.velocity, &format!("block {b} velocity"))?;
            if block.counts.len() != D {
                return Err(EngineError::InvalidScene(format!("block {b} counts")));
            }
            let volume = block.spacing.powi(D as i32);
            // Hydrostatic column: height measured against gravity, H the block's top.
            let hydro = match (block.hydrostatic, self.eos) {
                (true, Eos::Tait(t)) if gravity.norm() > 0.0 => {
                    let up = -gravity / gravity.norm();
                    let corner_top: f64 = (0..(1usize << D))
                        .map(|mask| {
                            let mut c = min;
                            for k in 0..D {
                                if mask & (1 << k) != 0 {
                                    c[k] += block.counts[k] as f64 * block.spacing;
                                }
                            }
                            up.dot(&c)
                        })
                        .fold(f64::MIN, f64::max);
                    Some((t, up, corner_top, gravity.norm()))
                }
                (true, _) => {
                    return Err(EngineError::InvalidScene(format!(
                        "block {b} is hydrostatic without gravity and the tait EOS"
                    )))
                }
                _ => None,
            };
            let radial = match &block.radial_velocity {
                Some(r) => Some((
                    vector::<D>(&r.centre, &format!("block {b} radial centre"))?,
                    r.speed,
                )),
                None => None,
            };
            let injection = match &block.energy_injection {
                Some(e) => Some((
                    vector::<D>(&e.centre, &format!("block {b} injection centre"))?,
                    e,
                )),
                None => None,
            };
            let first = init.x.len();
            let mut jitter = block
                .jitter
                .map(|a| (a * block.spacing, ChaCha8Rng::seed_from_u64(b as u64)));
            let mut injected: Vec<usize> = Vec::new();
            let total: usize = block.counts.iter().product();
            let mut idx = [0usize; D];
            for made in 0..total {
                if made.is_multiple_of(SETUP_POLL) {
                    cancel.check(0)?;
                }
                let mut x = min;
                for k in 0..D {
                    x[k] += (idx[k] as f64 + 0.5) * block.spacing;
                }
                if let Some((amplitude, rng)) = &mut jitter {
                    for k in 0..D {
                        x[k] += *amplitude * (rng.gen::<f64>() - 0.5);
                    }
                }
                let size = Vector::<D>::from_fn(|k, _| block.counts[k] as f64 * block.spacing);
                let side = size[0];
                let mut thermo = block.thermo;
                let rho = match (hydro, &block.velocity_field, self.eos) {
                    (Some((t, up, top, g)), _, _) => {
                        t.density(t.rho0 * g * (top - up.dot(&x)) + t.background_pressure)
                    }
                    // EDAC carries the field's pressure itself; the liquid stays at its density.
                    (None, Some(field), Eos::Tait(t)) if self.edac.is_some() => {
                        thermo = InitialThermo::Pressure(field.pressure(&x, &min, side, t.rho0)?);
                        block.density
                    }
                    (None, Some(field), Eos::Tait(t)) => {
                        t.density(field.pressure(&x, &min, side, t.rho0)? + t.background_pressure)
                    }
                    _ => block.density,
                };
                let vel = match radial {
                    Some((c, speed)) => {
                        let r = x - c;
                        let n = r.norm();
                        if n > 0.0 {
                            r * (speed / n)
                        } else {
                            Vector::zeros()
                        }
                    }
                    None => vel,
                };
                match block.kind {
                    BlockKind::Fluid => {
                        if let Some((c, e)) = &injection {
                            if (x - c).norm() <= e.radius {
                                injected.push(init.x.len());
                            }
                        }
                        init.x.push(x);
                        init.v.push(match &block.velocity_field {
                            Some(field) => field.velocity(&x, &min, &size)?,
                            None => vel,
                        });
                        init.m.push(rho * volume);
                        init.rho.push(rho);
                        init.thermo.push(thermo);
                    }
                    BlockKind::Wall => {
                        init.wall_x.push(x);
                        init.wall_v.push(vel);
                        init.wall_m.push(rho * volume);
                        init.wall_rho.push(rho);
                    }
                }
                for k in 0..D {
                    idx[k] += 1;
                    if idx[k] < block.counts[k] {
                        break;
                    }
                    idx[k] = 0;
                }
            }
            if let Some((_, e)) = injection {
                inject(&mut init, b, first, &injected, e)?;
            }
        }
        self.solid_layers(&mut init, cancel)?;
        Ok(init)
    }

    /// Wall particles just outside the faces of every `solid` axis: `⌈ζ η⌉` layers at the first
    /// fluid block's spacing, covering the face; a corner belongs to the slab of the higher axis.
    fn solid_layers<const D: usize>(
        &self,
        init: &mut InitialParticles<D>,
        cancel: Cancel<'_>,
    ) -> Result<(), EngineError> {
        if !self.boundaries.contains(&Boundary::Solid) {
            return Ok(());
        }
        let Some(fluid) = self.blocks.iter().find(|b| b.kind == BlockKind::Fluid) else {
            return Err(EngineError::InvalidScene(
                "solid faces need a fluid block".into(),
            ));
        };
        let dx = fluid.spacing;
        let layers = (self.kernel.support() * self.eta).ceil() as i64;
        let rho = match self.eos {
            Eos::Tait(t) => t.rho0,
            Eos::IdealGas(_) => fluid.density,
        };
        let (lo, hi) = (
            vector::<D>(&self.domain_min, "domain min")?,
            vector::<D>(&self.domain_max, "domain max")?,
        );
        for k in 0..D {
            if self.boundaries[k] != Boundary::Solid {
                continue;
            }
            // Per axis, the lattice coordinates the slab covers.
            let mut ranges: Vec<Vec<f64>> = Vec::with_capacity(D);
            for j in 0..D {
                let n = ((hi[j] - lo[j]) / dx).round() as i64;
                let cells: Vec<i64> = if j == k {
                    (-layers..0).chain(n..n + layers).collect()
                } else if self.boundaries[j] == Boundary::Solid && j < k {
                    (-layers..n + layers).collect()
                } else {
                    (0..n).collect()
                };
                ranges.push(
                    cells
                        .iter()
                        .map(|&i| lo[j] + (i as f64 + 0.5) * dx)
                        .collect(),
                );
            }
            let mut idx = [0usize; D];
            'slab: loop {
                if init.wall_x.len().is_multiple_of(SETUP_POLL) {
                    cancel.check(0)?;
                }
                let mut x = Vector::<D>::zeros();
                for j in 0..D {
                    x[j] = ranges[j][idx[j]];
                }
                init.wall_x.push(x);
                init.wall_v.push(Vector::zeros());
                init.wall_m.push(rho * dx.powi(D as i32));
                init.wall_rho.push(rho);
                for j in 0..D {
                    idx[j] += 1;
                    if idx[j] < ranges[j].len() {
                        continue 'slab;
                    }
                    idx[j] = 0;
                }
                break;
            }
        }
        Ok(())
    }

    /// The engine configuration in `D` dimensions.
    pub fn config<const D: usize>(&self) -> Result<Config<D>, EngineError> {
        if self.boundaries.len() != D {
            return Err(EngineError::InvalidScene("one boundary per axis".into()));
        }
        let mut boundaries = [Boundary::Periodic; D];
        boundaries.copy_from_slice(&self.boundaries);
        let gravity = match &self.gravity {
            Some(g) => Some(vector::<D>(g, "gravity")?),
            None => None,
        };
        Ok(Config {
            domain: Domain {
                min: vector(&self.domain_min, "domain min")?,
                max: vector(&self.domain_max, "domain max")?,
                boundaries,
            },
            kernel: self.kernel,
            eta: self.eta,
            smoothing: self.smoothing,
            density: self.density,
            terms: Terms {
                eos: self.eos,
                viscosity: self.viscosity,
                viscosity_switch: match (self.viscosity_switch, self.viscosity) {
                    (Some(sw), Some(v)) if v.takes_switch() => Some(sw),
                    (Some(_), _) => {
                        return Err(EngineError::InvalidScene(
                            "a viscosity switch needs a viscosity with a coefficient alpha \
                             (monaghan1992 or monaghan1997)"
                                .into(),
                        ))
                    }
                    (None, _) => None,
                },
                conductivity: self.conductivity,
                conductivity_switch: match (self.conductivity_switch, self.conductivity) {
                    (Some(sw), Some(_)) => Some(sw),
                    (Some(_), None) => {
                        return Err(EngineError::InvalidScene(
                            "a conductivity switch needs a conductivity".into(),
                        ))
                    }
                    (None, _) => None,
                },
                gravity,
                physical_viscosity: self.physical_viscosity,
                delta_sph: match (self.delta_sph, self.eos) {
                    (Some(delta), Eos::Tait(t)) => Some(DeltaSph { delta, c0: t.c0 }),
                    (Some(_), _) => {
                        return Err(EngineError::InvalidScene(
                            "delta-SPH needs the tait EOS".into(),
                        ))
                    }
                    (None, _) => None,
                },
                wall_slip: self.wall_slip,
                xsph: self.xsph,
                transport: self.transport,
                edac: match (self.edac, self.eos) {
                    (Some(alpha), Eos::Tait(t)) => Some(Edac { alpha, c0: t.c0 }),
                    (Some(_), _) => {
                        return Err(EngineError::InvalidScene("EDAC needs the tait EOS".into()))
                    }
                    (None, _) => None,
                },
            },
            integrator: self.integrator,
            time: self.time,
            shepard_every: self.shepard_every,
        })
    }
}

/// Adds `e.energy` to the particles `injected` of block `b` (whose first particle is `first`),
/// in proportion to their mass.
fn inject<const D: usize>(
    init: &mut InitialParticles<D>,
    b: usize,
    first: usize,
    injected: &[usize],
    e: &EnergyInjection,
) -> Result<(), EngineError> {
    let mass: f64 = injected.iter().map(|&i| init.m[i]).sum();
    if injected.is_empty() || mass <= 0.0 {
        return Err(EngineError::InvalidScene(format!(
            "block {b}: no particle within the energy injection radius {}",
            e.radius
        )));
    }
    let du = e.energy / mass;
    for &i in injected {
        match init.thermo[i] {
            InitialThermo::InternalEnergy(u) => {
                init.thermo[i] = InitialThermo::InternalEnergy(u + du)
            }
            _ => {
                return Err(EngineError::InvalidScene(format!(
                    "block {b}: an energy injection needs an internal energy (particle {})",
                    i - first
                )))
            }
        }
    }
    Ok(())
}

/// A full snapshot of the fluid particles, vectors padded to 3 components.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub t: f64,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    pub u: Vec<f64>,
    pub h: Vec<f64>,
    pub m: Vec<f64>,
}

/// A simulation of any dimension.
#[derive(Debug, Clone)]
pub enum AnySimulation {
    D1(Simulation<1>),
    D2(Simulation<2>),
    D3(Simulation<3>),
}

macro_rules! each {
    ($self:expr, $s:ident => $body:expr) => {
        match $self {
            AnySimulation::D1($s) => $body,
            AnySimulation::D2($s) => $body,
            AnySimulation::D3($s) => $body,
        }
    };
}

impl AnySimulation {
    pub fn new(scene: &Scene) -> Result<Self, EngineError> {
        Self::new_cancellable(scene, Cancel::NEVER)
    }

    /// [`Self::new`], polling `cancel` throughout the set-up ([`Simulation::new_cancellable`]).
    pub fn new_cancellable(scene: &Scene, cancel: Cancel<'_>) -> Result<Self, EngineError> {
        Ok(match scene.dimension {
            1 => AnySimulation::D1(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            2 => AnySimulation::D2(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            3 => AnySimulation::D3(Simulation::new_cancellable(
                scene.config()?,
                scene.particles_cancellable(cancel)?,
                cancel,
            )?),
            d => return Err(EngineError::InvalidScene(format!("dimension {d}"))),
        })
    }

    pub fn step(&mut self) -> Result<Diagnostics, EngineError> {
        each!(self, s => s.step())
    }

    /// [`Simulation::step_cancellable`].
    pub fn step_cancellable(&mut self, cancel: Cancel<'_>) -> Result<Diagnostics, EngineError> {
        each!(self, s => s.step_cancellable(cancel))
    }

    pub fn diagnostics(&self) -> Diagnostics {
        each!(self, s => s.diagnostics())
    }

    pub fn finished(&self) -> bool {
        each!(self, s => s.finished())
    }

    pub fn time(&self) -> f64 {
        each!(self, s => s.time())
    }

    pub fn end_time(&self) -> f64 {
        each!(self, s => s.config().time.end)
    }

    pub fn step_count(&self) -> u64 {
        each!(self, s => s.step_count())
    }

    pub fn particle_count(&self) -> usize {
        each!(self, s => s.particles().n_real)
    }

    pub fn refresh_state(&mut self) -> Result<(), EngineError> {
        each!(self, s => s.refresh_state())
    }

    /// Wall time per phase and the pair count since the simulation was built.
    pub fn phase_times(&self) -> crate::timing::PhaseTimes {
        each!(self, s => *s.phase_times())
    }

    /// Number of wall particles.
    pub fn wall_count(&self) -> usize {
        each!(self, s => s.particles().n_wall)
    }

    /// A snapshot of the wall particles (their extrapolated pressure and density included).
    pub fn boundary_frame(&self) -> Frame {
        each!(self, s => {
            let p = s.particles();
            let r = p.n_real..p.n_persistent();
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: p.x[r.clone()].iter().map(pad).collect(),
                v: p.v[r.clone()].iter().map(pad).collect(),
                rho: p.rho[r.clone()].to_vec(),
                p: p.p[r.clone()].to_vec(),
                u: if p.u.is_empty() { vec![0.0; p.n_wall] } else { p.u[r.clone()].to_vec() },
                h: p.h[r.clone()].to_vec(),
                m: p.m[r].to_vec(),
            }
        })
    }

    /// A snapshot of the fluid particles with the state [`AnySimulation::refresh_state`] would
    /// give (density and pressure at the frame's positions), leaving the run as it is. With the
    /// continuity equation that is the EOS of the frame's densities, so no copy of the
    /// simulation is made (a copy would double the peak memory at every frame).
    pub fn refreshed_frame(&self) -> Result<Frame, EngineError> {
        self.refreshed_frame_cancellable(Cancel::NEVER)
    }

    /// [`Self::refreshed_frame`], polling `cancel` inside the density pass of the copy.
    pub fn refreshed_frame_cancellable(&self, cancel: Cancel<'_>) -> Result<Frame, EngineError> {
        let continuity = each!(self, s => s.config().density == crate::DensityMethod::Continuity);
        if !continuity {
            let mut copy = self.clone();
            cancel.check(copy.step_count())?;
            each!(&mut copy, s => s.refresh_state_cancellable(cancel))?;
            return Ok(copy.frame());
        }
        let mut f = self.frame();
        let eos = each!(self, s => s.config().terms.eos);
        for i in 0..f.rho.len() {
            f.p[i] = eos.pressure_and_sound_speed(f.rho[i], f.u[i]).0;
        }
        Ok(f)
    }

    /// A snapshot of the fluid particles.
    pub fn frame(&self) -> Frame {
        each!(self, s => {
            let p = s.particles();
            let n = p.n_real;
            Frame {
                step: s.step_count(),
                t: s.time(),
                x: p.x[..n].iter().map(pad).collect(),
                v: p.v[..n].iter().map(pad).collect(),
                rho: p.rho[..n].to_vec(),
                p: p.p[..n].to_vec(),
                u: if p.u.is_empty() { vec![0.0; n] } else { p.u[..n].to_vec() },
                h: p.h[..n].to_vec(),
                m: p.m[..n].to_vec(),
            }
        })
    }
}
