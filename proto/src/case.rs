//! The validated case: plain Rust types whose invariants hold by construction.
//!
//! A [`Case`] is only made by [`crate::validate_case`] (or [`crate::parse_case`]): the structs
//! are `#[non_exhaustive]`, so their public fields can be read but not assembled outside this
//! crate. Once you hold a `Case`:
//! - every number is finite, every vector has `dimension` entries;
//! - the domain and every block box are non-empty, every box lies inside the domain and no two
//!   boxes overlap;
//! - every block's extent is a whole number of spacings (`counts`), and the total particle
//!   count is within [`Limits::max_particles`];
//! - every default is resolved (`eta` per kernel, `dt_min`, `frame_interval`, the reference
//!   region, the conductivity per equation of state) except the tait sound speed, which
//!   [`Case::sound_speed`] derives;
//! - a tait case's blocks carry no pressure ([`Thermo::FromDensity`]), a hydrostatic block has
//!   gravity and the tait equation of state, and there is at least one fluid block.

use crate::case_spec::{ReferenceOf, RiemannStateSpec};
use crate::error::FieldError;
use crate::validate::short;

/// Server- or caller-imposed limits on what a case may ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest total number of particles. Default: 20 000 000.
    pub max_particles: usize,
    /// Largest `time.max_steps`. Default: 100 000 000.
    pub max_steps: u64,
    /// Largest number of output frames a case may ask for: `⌈time.end / frame_interval⌉`
    /// plus the frame at t = 0. Default: 100 000.
    pub max_frames: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_particles: 20_000_000,
            max_steps: 100_000_000,
            max_frames: 100_000,
        }
    }
}

/// A validated simulation case.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Case {
    /// Name, 1 to 128 characters from `A-Z a-z 0-9 _ . -`.
    pub name: String,
    /// Number of space dimensions, 1 to 3.
    pub dimension: usize,
    /// The simulation box.
    pub domain: Domain,
    /// Blocks of particles, at least one.
    pub blocks: Vec<Block>,
    /// Physical model.
    pub physics: Physics,
    /// SPH numerics.
    pub sph: Sph,
    /// Time control.
    pub time: Time,
    /// Recording.
    pub output: Output,
    /// Exact solution to compare with, if any.
    pub reference: Option<Reference>,
}

impl Case {
    /// Total number of particles over all blocks, fluid and wall (not counting the layers the
    /// engine generates for `"solid"` axes).
    pub fn particle_count(&self) -> usize {
        self.blocks.iter().map(Block::particle_count).sum()
    }

    /// Number of particles in fluid blocks.
    pub fn fluid_particle_count(&self) -> usize {
        self.blocks_of(BlockKind::Fluid)
            .map(Block::particle_count)
            .sum()
    }

    /// Number of particles in wall blocks.
    pub fn wall_particle_count(&self) -> usize {
        self.blocks_of(BlockKind::Wall)
            .map(Block::particle_count)
            .sum()
    }

    fn blocks_of(&self, kind: BlockKind) -> impl Iterator<Item = &Block> {
        self.blocks.iter().filter(move |b| b.kind == kind)
    }

    /// The speed the flow is expected to reach at most (m/s, ≥ 0): the largest of
    /// - `sqrt(2·|g|·H)`, the speed of a free fall from the highest fluid to the lowest point,
    ///   H the largest height of a fluid block's top above the lowest point along −g of any
    ///   block (fluid or wall) and, when gravity has a component along an axis whose boundary
    ///   is not `"none"`, of the domain (whose faces hold the fluid there); 0 without gravity;
    /// - the largest |velocity| of any block, fluid or wall (a moving lid), or the amplitude
    ///   of its velocity field;
    /// - `physics.expected_max_speed`, if given.
    pub fn expected_max_speed(&self) -> f64 {
        let fall = match self.physics.gravity.as_deref() {
            Some(g) if norm(g) > 0.0 => (2.0 * norm(g) * self.fall_height(g)).sqrt(),
            _ => 0.0,
        };
        let moving = self
            .blocks
            .iter()
            .map(|b| match b.velocity_field {
                Some(VelocityField::TaylorGreen { amplitude }) => amplitude,
                Some(VelocityField::ShearLayers {
                    speed_difference,
                    seed_amplitude,
                    ..
                }) => 0.5 * speed_difference + seed_amplitude,
                None => norm(&b.velocity),
            })
            .fold(0.0, f64::max);
        let hint = self.physics.expected_max_speed.unwrap_or(0.0);
        fall.max(moving).max(hint)
    }

    /// H of [`Case::expected_max_speed`] for a non-zero gravity `g`.
    fn fall_height(&self, g: &[f64]) -> f64 {
        let up = up(g);
        let mut lowest = self
            .blocks
            .iter()
            .map(|b| height_range(&b.min, &b.max, &up).0)
            .fold(f64::INFINITY, f64::min);
        let held_by_domain = g
            .iter()
            .zip(&self.domain.boundaries)
            .any(|(&gk, &b)| gk != 0.0 && b != Boundary::None);
        if held_by_domain {
            lowest = lowest.min(height_range(&self.domain.min, &self.domain.max, &up).0);
        }
        self.blocks_of(BlockKind::Fluid)
            .map(|b| height_range(&b.min, &b.max, &up).1 - lowest)
            .fold(0.0, f64::max)
    }

    /// The tait sound speed c0 (m/s): the given one, or 10 × [`Case::expected_max_speed`]
    /// (always > 0: validation refuses a tait case where it would be 0). `None` for the ideal
    /// gas.
    pub fn sound_speed(&self) -> Option<f64> {
        match self.physics.eos {
            Eos::IdealGas { .. } => None,
            Eos::Tait { c0: Some(c0), .. } => Some(c0),
            Eos::Tait { c0: None, .. } => Some(SOUND_SPEED_FACTOR * self.expected_max_speed()),
        }
    }

    /// Advice that does not make the case invalid, each at the pointer of the value concerned:
    /// a given tait `c0` below 10 × [`Case::expected_max_speed`] (density errors above 1 %).
    pub fn warnings(&self) -> Vec<FieldError> {
        let mut warnings = Vec::new();
        if let Eos::Tait { c0: Some(c0), .. } = self.physics.eos {
            let speed = self.expected_max_speed();
            if c0 < SOUND_SPEED_FACTOR * speed {
                warnings.push(FieldError::new(
                    "/physics/eos/tait/c0",
                    format!(
                        "c0 = {} is less than 10 × the expected maximum speed {} (= {}): \
                         density errors above 1 %",
                        short(c0),
                        significant(speed),
                        significant(SOUND_SPEED_FACTOR * speed)
                    ),
                ));
            }
        }
        warnings
    }
}

/// c0 is this many times the expected maximum speed: the Mach number stays ≤ 0.1, so the
/// density varies by about 1 % (`δρ/ρ ~ M²`).
const SOUND_SPEED_FACTOR: f64 = 10.0;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The unit vector against a non-zero gravity `g`.
fn up(g: &[f64]) -> Vec<f64> {
    let n = norm(g);
    g.iter().map(|x| -x / n).collect()
}

/// The lowest and highest height `x·up` over the box `[min, max]`.
fn height_range(min: &[f64], max: &[f64], up: &[f64]) -> (f64, f64) {
    min.iter()
        .zip(max)
        .zip(up)
        .fold((0.0, 0.0), |(lo, hi), ((a, b), u)| {
            let (x, y) = (a * u, b * u);
            (lo + x.min(y), hi + x.max(y))
        })
}

/// `x` to three significant digits, trailing zeros dropped: `1.98090` → `1.98`.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let decimals = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The simulation box, `min[i] < max[i]` on every axis.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Domain {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
    /// Boundary condition per axis.
    pub boundaries: Vec<Boundary>,
}

/// Boundary condition on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Wrap around to the opposite face.
    Periodic,
    /// Reflecting free-slip wall at both faces, by mirror ghosts (for gases).
    Wall,
    /// Nothing at the faces; walls come from wall blocks.
    None,
    /// Layers of wall particles generated just outside both faces, at the spacing of the
    /// nearest fluid block, with the condition of [`Physics::wall_slip`].
    Solid,
}

/// A block of particles on a regular lattice.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Block {
    /// Fluid or wall.
    pub kind: BlockKind,
    /// Lower corner of the box.
    pub min: Vec<f64>,
    /// Upper corner of the box.
    pub max: Vec<f64>,
    /// Lattice spacing, > 0.
    pub spacing: f64,
    /// Lattice points per axis, each ≥ 1: `(max − min)/spacing`, a whole number.
    pub counts: Vec<usize>,
    /// Initial density, > 0; for a hydrostatic block, the density at its free surface (= ρ0):
    /// the engine derives the density below it from the depth.
    pub density: f64,
    /// Initial thermodynamic state: [`Thermo::FromDensity`] for wall blocks and with the tait
    /// equation of state, a pressure or internal energy for fluid blocks of an ideal gas.
    pub initial: Thermo,
    /// Initial velocity; a wall block's prescribed velocity for the whole run.
    pub velocity: Vec<f64>,
    /// Start at hydrostatic equilibrium (fluid blocks only, with gravity and the tait
    /// equation of state): the density follows the depth through the Tait EOS (in the
    /// engine's scene, tested in `runner/tests/hydrostatic_init.rs`).
    pub hydrostatic: bool,
    /// Energy deposited near a point (ideal gas, with an initial internal energy), if any.
    pub energy_injection: Option<EnergyInjection>,
    /// A radial initial velocity replacing [`Block::velocity`], if any.
    pub radial_velocity: Option<RadialVelocity>,
    /// A velocity field replacing `velocity` (fluid blocks only).
    pub velocity_field: Option<VelocityField>,
    /// Random displacement of the particles from their sites, as a fraction of the spacing.
    pub jitter: Option<f64>,
}

/// Energy shared, in proportion to mass, among a block's particles within `radius` of
/// `centre`; at least one lattice point lies within it.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyInjection {
    /// The point, inside the block's box.
    pub centre: Vec<f64>,
    /// Radius, > 0.
    pub radius: f64,
    /// Total energy, > 0.
    pub energy: f64,
}

/// The initial velocity `speed·(x − centre)/|x − centre|` (0 at the centre).
#[derive(Debug, Clone, PartialEq)]
pub struct RadialVelocity {
    /// The point.
    pub centre: Vec<f64>,
    /// Speed away from the centre (negative: towards it), finite.
    pub speed: f64,
}

/// An initial velocity field over a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocityField {
    /// The Taylor–Green vortex filling a square 2D block, amplitude > 0.
    TaylorGreen { amplitude: f64 },
    /// Two shear layers with a seeded v_y mode: Δv > 0, thickness ≥ 0, seed amplitude > 0,
    /// seed modes ≥ 1, on a 2D block.
    ShearLayers {
        speed_difference: f64,
        thickness: f64,
        seed_amplitude: f64,
        seed_modes: u32,
    },
}

/// What the particles of a block are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockKind {
    /// Fluid particles.
    Fluid,
    /// Fixed boundary particles moving with the block's velocity (Adami et al. 2012): their
    /// positions never change, so a moving wall slides along itself.
    Wall,
}

impl Block {
    /// Number of particles in the block: the product of `counts`.
    pub fn particle_count(&self) -> usize {
        self.counts.iter().product()
    }

    /// Mass of each particle of the block: `density·spacing^d` (for a hydrostatic block,
    /// of a particle at the free surface).
    pub fn particle_mass(&self) -> f64 {
        self.density * self.spacing.powi(self.counts.len() as i32)
    }

    /// Position of lattice point `index` (one index per axis): `min + (i + 1/2)·spacing`.
    pub fn position(&self, index: &[usize]) -> Vec<f64> {
        self.min
            .iter()
            .zip(index)
            .map(|(lo, &i)| lo + (i as f64 + 0.5) * self.spacing)
            .collect()
    }
}

/// The initial thermodynamic state of a block, besides its density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thermo {
    /// Initial pressure, > 0 (ideal gas).
    Pressure(f64),
    /// Initial specific internal energy, > 0 (ideal gas).
    InternalEnergy(f64),
    /// Nothing besides the density: with the tait equation of state the pressure follows from
    /// the density; for wall blocks the engine extrapolates it from the fluid (Adami et al.
    /// 2012).
    FromDensity,
}

/// The physical model.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Physics {
    /// Equation of state.
    pub eos: Eos,
    /// Artificial viscosity.
    pub viscosity: Viscosity,
    /// Per-particle viscosity coefficients; `None` unless the viscosity has an α.
    pub viscosity_switch: ViscositySwitch,
    /// Artificial conductivity; always `None` with the tait equation of state.
    pub conductivity: Conductivity,
    /// Per-particle conductivity coefficients; `None` without a conductivity.
    pub conductivity_switch: ConductivitySwitch,
    /// Physical (laminar) viscosity.
    pub physical_viscosity: PhysicalViscosity,
    /// Uniform gravity (m/s²), `dimension` entries, if any.
    pub gravity: Option<Vec<f64>>,
    /// The tangential condition at solid walls (wall blocks and `"solid"` axes).
    pub wall_slip: WallSlip,
    /// The user's hint for the largest flow speed (m/s, > 0), if given; see
    /// [`Case::expected_max_speed`].
    pub expected_max_speed: Option<f64>,
}

/// Equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Eos {
    /// Ideal gas `p = (γ − 1)ρu`, γ > 1.
    IdealGas {
        /// Adiabatic index, > 1.
        gamma: f64,
    },
    /// Tait/Cole liquid `p = B((ρ/ρ0)^γ − 1) + background_pressure`, `B = ρ0·c0²/γ`.
    Tait {
        /// Rest density (kg/m³), > 0.
        rho0: f64,
        /// Sound speed (m/s), > 0, if given; [`Case::sound_speed`] resolves it.
        c0: Option<f64>,
        /// Exponent, > 1 (default 7).
        gamma: f64,
        /// Background pressure (Pa), ≥ 0 (default 0); > 0 with the transport velocity.
        background_pressure: f64,
    },
}

/// Physical (laminar) viscosity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhysicalViscosity {
    /// Inviscid.
    None,
    /// Morris, Fox & Zhu (1997) laminar viscosity.
    Morris1997 {
        /// Kinematic viscosity (m²/s), > 0.
        nu: f64,
    },
}

/// The tangential condition at solid walls (Adami et al. 2012).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallSlip {
    /// The fluid takes the wall's velocity at the wall.
    NoSlip,
    /// No tangential stress at the wall.
    FreeSlip,
}

/// Artificial viscosity; every coefficient ≥ 0, every ε > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viscosity {
    /// None.
    None,
    /// Monaghan (1992).
    Monaghan1992 {
        /// Linear coefficient.
        alpha: f64,
        /// Quadratic coefficient.
        beta: f64,
        /// Softening.
        epsilon: f64,
    },
    /// Cleary (1998).
    Cleary1998 {
        /// Coefficient.
        alpha: f64,
        /// Softening.
        epsilon: f64,
    },
    /// Monaghan (1997), signal-velocity form.
    Monaghan1997 {
        /// Coefficient.
        alpha: f64,
        /// Signal-velocity coefficient.
        beta: f64,
    },
}

/// Artificial-viscosity switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViscositySwitch {
    /// The viscosity's α everywhere.
    None,
    /// Morris & Monaghan (1997); the ceiling is the viscosity's α.
    MorrisMonaghan1997 {
        /// Floor, in [0, the viscosity's α].
        alpha_min: f64,
        /// σ of `τ = h/(σ c)`, > 0.
        decay: f64,
    },
}

/// Artificial-conductivity switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConductivitySwitch {
    /// The conductivity's α_u everywhere.
    None,
    /// Price (2008); the ceiling is the conductivity's α_u.
    Price2008 {
        /// Floor, in [0, the conductivity's α_u].
        alpha_u_min: f64,
        /// σ of `τ = h/(σ c)`, > 0.
        decay: f64,
    },
}

/// Artificial conductivity; coefficients ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Conductivity {
    /// None.
    None,
    /// Price (2008).
    Price2008 {
        /// Coefficient.
        alpha_u: f64,
    },
}

/// SPH numerics.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Sph {
    /// Smoothing kernel.
    pub kernel: Kernel,
    /// `h = eta·(m/ρ)^(1/d)`, in [0.5, 4]; the kernel's default when the case gave none.
    pub eta: f64,
    /// `true`: h solved with the density each step; `false`: h fixed at its t = 0 value.
    pub adaptive_h: bool,
    /// Relative tolerance of the h iteration, in (0, 0.1].
    pub h_tolerance: f64,
    /// Density estimate.
    pub density: DensityMethod,
    /// Shepard-normalise the summation density.
    pub shepard: bool,
    /// Time integrator.
    pub integrator: Integrator,
    /// δ-SPH density diffusion coefficient δ in [0, 1], if any (continuity density only).
    pub delta_sph: Option<f64>,
    /// Shepard re-initialisation of the continuity density every k ≥ 1 steps, if any
    /// (continuity density only).
    pub shepard_every: Option<u32>,
    /// XSPH coefficient ε in [0, 1], if any.
    pub xsph: Option<f64>,
    /// Particle shifting.
    pub shifting: Shifting,
    /// How a liquid's pressure is found.
    pub pressure: Pressure,
}

/// How a liquid's pressure is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pressure {
    /// From the density, by the equation of state.
    EquationOfState,
    /// Evolved by the EDAC equation with damping coefficient α (tait equation of state only).
    Edac { alpha: f64 },
}

/// Particle shifting against the tensile instability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shifting {
    /// None.
    None,
    /// Adami et al. (2013) transport velocity, with the tait background pressure (> 0).
    TransportVelocity,
}

/// Smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// M4 cubic B-spline.
    CubicSpline,
    /// M6 quintic B-spline.
    QuinticSpline,
    /// Wendland C2.
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
}

impl Kernel {
    /// The η used when the case gives none.
    pub fn default_eta(self) -> f64 {
        match self {
            Kernel::CubicSpline => 1.2,
            Kernel::QuinticSpline => 1.0,
            Kernel::WendlandC2 => 1.3,
            Kernel::WendlandC4 => 1.5,
        }
    }
}

/// Density estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityMethod {
    /// Kernel summation.
    Summation,
    /// Continuity equation.
    Continuity,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Drift–kick–drift velocity Verlet.
    VerletDkd,
    /// Kick–drift–kick leapfrog.
    LeapfrogKdk,
}

/// Time control.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Time {
    /// End time, > 0.
    pub end: f64,
    /// Courant factor, in (0, 1].
    pub cfl: f64,
    /// Acceleration-limit factor, in (0, 1].
    pub acceleration_factor: f64,
    /// Fixed step in (0, end], if any.
    pub fixed_dt: Option<f64>,
    /// Smallest allowed step, in (0, end).
    pub dt_min: f64,
    /// Step budget, in [1, Limits::max_steps].
    pub max_steps: u64,
}

/// Recording.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Output {
    /// Simulation time between frames, > 0.
    pub frame_interval: f64,
}

/// An exact solution to compare with: the wire's [`ReferenceOf`] with its shock tube
/// validated. Every other variant's values are checked (finite, positive or non-zero as its
/// fields say, axes below the dimension, points inside the domain) but keep their spec shape.
pub type Reference = ReferenceOf<ShockTube>;

/// A Riemann problem along one axis, validated: both states have density and pressure > 0.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ShockTube {
    /// Diaphragm position, strictly inside the domain along `axis`.
    pub diaphragm: f64,
    /// Tube axis, < dimension.
    pub axis: usize,
    /// State below the diaphragm.
    pub left: RiemannStateSpec,
    /// State above the diaphragm.
    pub right: RiemannStateSpec,
    /// `[from, to]` inside the domain along `axis`, from < to (the domain when not given).
    pub region: [f64; 2],
}
