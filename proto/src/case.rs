//! The validated case: plain Rust types whose invariants hold by construction.
//!
//! A [`Case`] is only made by [`crate::validate_case`] (or [`crate::parse_case`]): the structs
//! are `#[non_exhaustive]`, so their public fields can be read but not assembled outside this
//! crate. Where validation only checks a part of the case, the case holds that part's wire
//! type (`EosSpec`, `ViscositySpec`, `KernelSpec`, `DomainSpec`, `TimeSpec`, …): one type per
//! concept. It has a type of its own only where validation changes the shape: a [`Block`]
//! (its lattice counted, its thermodynamic state resolved), [`Physics`] (the conductivity
//! resolved per equation of state), [`Sph`] (η resolved per kernel), [`Output`] (the frame
//! interval resolved from the end time). Once you hold a `Case`:
//! - every number is finite, every vector has `dimension` entries;
//! - the domain and every block box are non-empty, every box lies inside the domain and no two
//!   boxes overlap;
//! - every block's lattice holds at least one site per axis (`counts`, as many as fit, anchored
//!   at the box's `min`), and the total count of lattice sites is within
//!   [`Limits::max_particles`];
//! - a block's `region`, if any, is valid: each mesh closed and non-degenerate, placed;
//! - every default is resolved (`eta` per kernel, `frame_interval`, the reference region, the
//!   conductivity per equation of state) except two that follow from other values and are
//!   derived on demand: the tait sound speed ([`Case::sound_speed`]) and the smallest step
//!   ([`TimeSpec::resolved_dt_min`]);
//! - a tait case's blocks carry no pressure ([`Thermo::FromDensity`]), a hydrostatic block has
//!   gravity and the tait equation of state, and there is at least one fluid block.

use crate::case_spec::{
    BlockKindSpec, BoundarySpec, ConductivitySpec, ConductivitySwitchSpec, DensitySpec, DomainSpec,
    EnergyInjectionSpec, EosSpec, InitialStateSpec, IntegratorSpec, KernelSpec, MotionSpec,
    PhysicalViscositySpec, PrecisionSpec, PressureSpec, RadialVelocitySpec, ReferenceOf,
    RiemannStateSpec, ShiftingSpec, SmoothingSpec, TimeSpec, VelocityFieldSpec, ViscositySpec,
    ViscositySwitchSpec, WallSpec,
};
use crate::error::FieldError;
use crate::numbers::{short, significant};
use crate::region::Region;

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
    pub domain: DomainSpec,
    /// Blocks of particles, at least one.
    pub blocks: Vec<Block>,
    /// Physical model.
    pub physics: Physics,
    /// SPH numerics.
    pub sph: Sph,
    /// Time control.
    pub time: TimeSpec,
    /// Recording.
    pub output: Output,
    /// Exact solution to compare with, if any.
    pub reference: Option<Reference>,
    /// The earlier job and time to branch from, if any (the server resolves it).
    pub initial_state: Option<InitialStateSpec>,
}

impl Case {
    /// Total number of particles over all blocks, fluid and wall (not counting the layers the
    /// engine generates for `"solid"` axes).
    pub fn particle_count(&self) -> usize {
        self.blocks.iter().map(Block::particle_count).sum()
    }

    /// Number of particles in fluid blocks.
    pub fn fluid_particle_count(&self) -> usize {
        self.blocks_of(BlockKindSpec::Fluid)
            .map(Block::particle_count)
            .sum()
    }

    /// Number of particles in wall blocks.
    pub fn wall_particle_count(&self) -> usize {
        self.blocks_of(BlockKindSpec::Wall)
            .map(Block::particle_count)
            .sum()
    }

    fn blocks_of(&self, kind: BlockKindSpec) -> impl Iterator<Item = &Block> {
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
                Some(VelocityFieldSpec::TaylorGreen { amplitude }) => amplitude,
                Some(VelocityFieldSpec::ShearLayers {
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
            .any(|(&gk, &b)| gk != 0.0 && b != BoundarySpec::None);
        if held_by_domain {
            lowest = lowest.min(height_range(&self.domain.min, &self.domain.max, &up).0);
        }
        self.blocks_of(BlockKindSpec::Fluid)
            .map(|b| height_range(&b.min, &b.max, &up).1 - lowest)
            .fold(0.0, f64::max)
    }

    /// The tait sound speed c0 (m/s): the given one, or 10 × [`Case::expected_max_speed`]
    /// (always > 0: validation refuses a tait case where it would be 0). `None` for the ideal
    /// gas.
    pub fn sound_speed(&self) -> Option<f64> {
        match self.physics.eos {
            EosSpec::IdealGas { .. } => None,
            EosSpec::Tait { c0: Some(c0), .. } => Some(c0),
            EosSpec::Tait { c0: None, .. } => Some(SOUND_SPEED_FACTOR * self.expected_max_speed()),
        }
    }

    /// Advice that does not make the case invalid, each at the pointer of the value concerned:
    /// a given tait `c0` below 10 × [`Case::expected_max_speed`] (density errors above 1 %).
    pub fn warnings(&self) -> Vec<FieldError> {
        let mut warnings = Vec::new();
        if let EosSpec::Tait { c0: Some(c0), .. } = self.physics.eos {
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

/// A block of particles on a regular lattice.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Block {
    /// Fluid or wall.
    pub kind: BlockKindSpec,
    /// Lower corner of the box.
    pub min: Vec<f64>,
    /// Upper corner of the box.
    pub max: Vec<f64>,
    /// Lattice spacing, > 0.
    pub spacing: f64,
    /// Lattice points per axis, each ≥ 1: as many as fit in `max − min` (see
    /// [`Block::filled_max`]).
    pub counts: Vec<usize>,
    /// Initial density, > 0; for a hydrostatic block, the density at its free surface (= ρ0):
    /// the engine derives the density below it from the depth.
    pub density: f64,
    /// Initial thermodynamic state: [`Thermo::FromDensity`] for wall blocks and with the tait
    /// equation of state, a pressure or internal energy for fluid blocks of an ideal gas.
    pub initial: Thermo,
    /// Initial velocity (zero when not given); a wall block's prescribed velocity for the
    /// whole run.
    pub velocity: Vec<f64>,
    /// Start at hydrostatic equilibrium (fluid blocks only, with gravity and the tait
    /// equation of state): the density follows the depth through the Tait EOS (in the
    /// engine's scene, tested in `runner/tests/hydrostatic_init.rs`).
    pub hydrostatic: bool,
    /// Energy deposited near a point (a fluid block of an ideal gas with an initial internal
    /// energy; at least one lattice point within the radius), if any.
    pub energy_injection: Option<EnergyInjectionSpec>,
    /// A radial initial velocity replacing [`Block::velocity`] (fluid blocks only), if any.
    pub radial_velocity: Option<RadialVelocitySpec>,
    /// A velocity field replacing `velocity` (fluid blocks only; 2D, and for the Taylor–Green
    /// vortex a square box), if any.
    pub velocity_field: Option<VelocityFieldSpec>,
    /// Random displacement of the particles from their sites, as a fraction of the spacing.
    pub jitter: Option<f64>,
    /// The prescribed motion of a wall block, if any.
    pub motion: Option<MotionSpec>,
    /// The block's name (unique), if any: what a force probe calls a wall block.
    pub name: Option<String>,
    /// The shape the lattice fills, if the block gave a `region` (then `min` and `max` are its
    /// bounding box, and the engine keeps only the sites inside it).
    pub region: Option<Region>,
    /// A wall block's thickness in spacings (≥ 1): only the sites within it of the surface
    /// are kept. `None`: the whole box or region.
    pub layers: Option<u32>,
}

impl Block {
    /// Number of lattice sites of the block: the product of `counts`. It is the number of
    /// particles of a box block without `layers`; for a region or a wall's layers it is an
    /// upper bound (the engine keeps the sites inside, and the run reports their number).
    pub fn particle_count(&self) -> usize {
        self.counts.iter().product()
    }

    /// The upper corner of what the lattice fills: `min + counts·spacing`, at most `max` (the
    /// lattice is anchored at `min`; a box need not be a whole number of spacings).
    pub fn filled_max(&self) -> Vec<f64> {
        self.min
            .iter()
            .zip(&self.counts)
            .map(|(lo, &n)| lo + n as f64 * self.spacing)
            .collect()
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

/// The physical model: [`crate::PhysicsSpec`] with the conductivity resolved.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Physics {
    /// Equation of state: γ > 1; for tait, ρ0 > 0, c0 > 0 if given ([`Case::sound_speed`]
    /// resolves it), background pressure ≥ 0 (> 0 with the transport velocity).
    pub eos: EosSpec,
    /// Artificial viscosity; every coefficient ≥ 0, every ε > 0.
    pub viscosity: ViscositySpec,
    /// Per-particle viscosity coefficients: only with a viscosity that has an α, and the floor
    /// in [0, that α].
    pub viscosity_switch: ViscositySwitchSpec,
    /// Artificial conductivity (α_u ≥ 0), resolved: Price (2008) with α_u = 1 for the ideal
    /// gas when not given; always `None` with the tait equation of state.
    pub conductivity: ConductivitySpec,
    /// Per-particle conductivity coefficients: only with a conductivity, and the floor in
    /// [0, its α_u].
    pub conductivity_switch: ConductivitySwitchSpec,
    /// Physical (laminar) viscosity, ν > 0.
    pub physical_viscosity: PhysicalViscositySpec,
    /// Uniform gravity (m/s²), `dimension` entries, if any.
    pub gravity: Option<Vec<f64>>,
    /// Solid walls (wall blocks and `"solid"` axes): their tangential condition.
    pub wall: WallSpec,
    /// The user's hint for the largest flow speed (m/s, > 0), if given; see
    /// [`Case::expected_max_speed`].
    pub expected_max_speed: Option<f64>,
}

/// SPH numerics: [`crate::SphSpec`] with η resolved.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Sph {
    /// Smoothing kernel.
    pub kernel: KernelSpec,
    /// `h = eta·(m/ρ)^(1/d)`, in [0.5, 4]; the kernel's default when the case gave none.
    pub eta: f64,
    /// How h evolves: solved with the density each step, or fixed at its t = 0 value.
    pub smoothing_length: SmoothingSpec,
    /// Relative tolerance of the h iteration, in (0, 0.1].
    pub h_tolerance: f64,
    /// Density estimate.
    pub density: DensitySpec,
    /// Shepard-normalise the summation density.
    pub shepard: bool,
    /// Time integrator.
    pub integrator: IntegratorSpec,
    /// δ-SPH density diffusion coefficient δ in [0, 1], if any (continuity density and the
    /// tait equation of state only).
    pub delta_sph: Option<f64>,
    /// Shepard re-initialisation of the continuity density every k ≥ 1 steps, if any
    /// (continuity density only).
    pub shepard_every: Option<u32>,
    /// XSPH coefficient ε in [0, 1], if any.
    pub xsph: Option<f64>,
    /// Particle shifting (the transport velocity only with the tait equation of state and a
    /// background pressure > 0).
    pub shifting: ShiftingSpec,
    /// How a liquid's pressure is found (EDAC's α in (0, 10], tait equation of state only).
    pub pressure: PressureSpec,
    /// The float type of the pair loop's arithmetic ("mixed" only for the plain pair loop).
    pub precision: PrecisionSpec,
}

/// Recording.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Output {
    /// Simulation time between frames, > 0.
    pub frame_interval: f64,
    /// Simulation time between checkpoints, > 0, if the case asks for them.
    pub checkpoint_interval: Option<f64>,
    /// The probes, validated (names unique, points inside the domain, bodies that exist).
    pub probes: Vec<Probe>,
}

/// One validated probe.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Probe {
    pub name: String,
    /// Simulation time between samples, > 0.
    pub interval: f64,
    pub kind: ProbeKind,
}

/// What a validated probe measures: exactly one of the spec's four.
#[derive(Debug, Clone, PartialEq)]
pub enum ProbeKind {
    Point(crate::case_spec::PointProbeSpec),
    Line(crate::case_spec::LineProbeSpec),
    WaveGauge(crate::case_spec::WaveGaugeSpec),
    Force(crate::case_spec::ForceProbeSpec),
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
