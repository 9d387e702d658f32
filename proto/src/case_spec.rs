//! The case JSON as it travels on the wire (`…Spec` types).
//!
//! These types only describe the shape of the document: serde rejects unknown keys and
//! mistyped values, and fills in every documented default. Whether the values make sense is
//! checked by [`crate::validate_case`], which turns a [`CaseSpec`] into a [`crate::Case`]; the
//! case keeps each part whose shape validation does not change as its `…Spec` type.
//!
//! The doc comments on the fields are the descriptions of the published JSON Schema
//! (`proto/case.schema.json`, `GET /v1/schema/case`).

mod motion;
mod physics;
mod probes;
mod reference;
mod region;
mod sph;

pub use motion::{AngleSpec, MotionSpec, RotationSpec, TranslationSpec};
pub use physics::{
    ConductivitySpec, ConductivitySwitchSpec, EosSpec, PhysicalViscositySpec, PhysicsSpec,
    ViscositySpec, ViscositySwitchSpec, WallSlipSpec, WallSpec,
};
pub use probes::{ForceProbeSpec, LineProbeSpec, PointProbeSpec, ProbeSpec, WaveGaugeSpec};
pub use reference::{
    CouetteSpec, DamBreakSpec, HydrostaticSpec, KelvinHelmholtzSpec, LidDrivenCavitySpec, NohSpec,
    PoiseuilleSpec, ReferenceOf, ReferenceSpec, RiemannStateSpec, SedovSpec, ShockTubeSpec,
    TaylorGreenSpec,
};
pub use region::{CylinderSpec, GeometryFileSpec, MeshSpec, PolygonSpec, RegionSpec, SphereSpec};
pub use sph::{
    DensitySpec, IntegratorSpec, KernelSpec, PrecisionSpec, PressureSpec, ShiftingSpec,
    SmoothingSpec, SphSpec,
};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A simulation case: the domain, the particles that fill it, the physics and numerics, how
/// long to run and what to record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Name of the case: 1 to 128 characters from `A-Z a-z 0-9 _ . -`.
    #[schemars(length(min = 1, max = 128), regex(pattern = r"^[A-Za-z0-9_.\-]+$"))]
    pub name: String,
    /// Number of space dimensions: 1, 2 or 3. Every vector in the case has this many entries.
    #[schemars(range(min = 1, max = 3))]
    pub dimension: u8,
    /// The simulation box and what happens at its faces.
    pub domain: DomainSpec,
    /// Blocks of particles, at least one; each fills a box with a regular lattice. Blocks must
    /// lie inside the domain and must not overlap.
    #[schemars(length(min = 1))]
    pub particles: Vec<BlockSpec>,
    /// Physical model: equation of state, viscosity, conductivity, gravity. Default: every
    /// field at its own default.
    #[serde(default)]
    pub physics: PhysicsSpec,
    /// SPH numerics: kernel, smoothing length, density estimate, integrator. Default: every
    /// field at its own default.
    #[serde(default)]
    pub sph: SphSpec,
    /// End time and time-step control.
    pub time: TimeSpec,
    /// What is recorded. Default: every field at its own default.
    #[serde(default)]
    pub output: OutputSpec,
    /// Exact solution to compare the run with. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceSpec>,
    /// Start from the state of an earlier job of the same server rather than from the blocks
    /// (a branch): its checkpoint nearest `time`. The particle set must be the source's
    /// (the same domain and blocks); physics, numerics, time and output may differ.
    /// Default: none (start from the blocks at t = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_state: Option<InitialStateSpec>,
    /// Geometry files the case's mesh regions name, by name: the file's path relative to the
    /// case file's folder (1 to 128 characters; segments from `A-Z a-z 0-9 _ . -`, none `.` or
    /// `..`, joined by `/`; ending in `.stl`). `sph run` and `sph submit` fill it from the files
    /// beside the case; a multipart `POST /v1/jobs` may carry them as parts instead.
    /// Default: none.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub geometry: BTreeMap<String, GeometryFileSpec>,
}

/// Where a branch starts: a job and a simulation time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialStateSpec {
    /// The id of the earlier job (a ULID, as `POST /v1/jobs` returned it).
    #[schemars(length(equal = 26))]
    pub job: String,
    /// Simulation time (≥ 0) of the source's state to start from: its checkpoint nearest it.
    pub time: f64,
}

/// The simulation domain: an axis-aligned box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner, `dimension` entries.
    pub min: Vec<f64>,
    /// Upper corner, `dimension` entries, each greater than the matching `min`.
    pub max: Vec<f64>,
    /// Boundary condition on each axis (both faces), `dimension` entries.
    pub boundaries: Vec<BoundarySpec>,
}

/// Boundary condition on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BoundarySpec {
    /// Particles leaving through one face re-enter through the opposite one.
    Periodic,
    /// A reflecting, free-slip wall at both faces made of mirror ghosts (for gases).
    Wall,
    /// Nothing at the faces: walls, if any, come from wall blocks (`"kind": "wall"`). A
    /// particle leaving the domain stops the run.
    None,
    /// Solid walls at both faces: the engine generates layers of wall particles just outside
    /// them, at the spacing of the nearest fluid block, with the condition of `physics.wall`
    /// (Adami et al. 2012; for liquids).
    Solid,
}

/// A block of particles on a regular lattice filling a box or a region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    /// The box the lattice fills; it must lie inside the domain (wall blocks too). Give
    /// exactly one of `box` and `region`.
    #[serde(rename = "box", default, skip_serializing_if = "Option::is_none")]
    pub box_region: Option<BoxSpec>,
    /// Lattice spacing (> 0). Particles sit at `min + (i + 1/2)·spacing` on every axis, as
    /// many as fit in the box (anchored at `min`; the summary reports the filled extent).
    /// Particle mass is `density·spacing^dimension`.
    pub spacing: f64,
    /// Initial mass density (> 0). For a hydrostatic block, the density at its free surface,
    /// which must be the tait `rho0`.
    pub density: f64,
    /// Initial pressure (> 0). Fluid blocks with the ideal gas give exactly one of `pressure`
    /// and `internal_energy`; with the tait equation of state, and for wall blocks, neither.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// Initial specific internal energy (> 0). Fluid blocks with the ideal gas give exactly one
    /// of `pressure` and `internal_energy`; with the tait equation of state, and for wall
    /// blocks, neither.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub internal_energy: Option<f64>,
    /// Initial velocity, `dimension` entries; for a wall block, its prescribed velocity for the
    /// whole run. Default: zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// What the particles are. Default: `"fluid"`.
    #[serde(default)]
    pub kind: BlockKindSpec,
    /// Start a fluid block at hydrostatic equilibrium: the initial density follows from the
    /// tait equation of state with `p − background_pressure = ρ0·|g|·(H − z')`, z' the height
    /// against gravity and H the block's top (its free surface is the block's upper face
    /// against gravity). Needs `physics.gravity` and the tait equation of state. Default:
    /// false.
    #[serde(default)]
    pub hydrostatic: bool,
    /// Deposit an energy in this block's particles near a point: a point explosion
    /// (Sedov–Taylor). Needs the ideal gas and the block's `internal_energy`. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_injection: Option<EnergyInjectionSpec>,
    /// Start the particles moving radially from a point at a uniform speed (negative: towards
    /// it), instead of a uniform `velocity` (Noh's implosion). A particle at the point itself
    /// starts at rest. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radial_velocity: Option<RadialVelocitySpec>,
    /// A velocity field over the block instead of the uniform `velocity` (fluid blocks only).
    /// Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_field: Option<VelocityFieldSpec>,
    /// Displace every particle from its lattice site by a random offset, uniform in
    /// `[−a/2, a/2]·spacing` on each axis, with `a` in [0, 0.5]. The offsets come from a fixed
    /// seed (the block's index), so runs stay reproducible. A perfect lattice is a symmetric
    /// state that a straining flow can deform without the transport velocity noticing (its
    /// correction vanishes on any uniformly strained lattice); a jittered start lets it act
    /// from the first step (the Taylor–Green vortex; PySPH's `--perturb`). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
    /// A prescribed motion: translation and/or rotation, sinusoidal or tabulated (wall blocks
    /// only, without `velocity`). Default: none (the wall stays where it is).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
    /// The block's name, unique among the blocks (letters, digits, `_`, `-`, `.`; at most 64
    /// characters; not a `solid_…` face name): a force probe names a wall block by it.
    /// Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The shape the lattice fills instead of a `box` (exactly one of the two): the lattice is
    /// anchored at its bounding box's lower corner and keeps the sites inside. Its bounding
    /// box must lie inside the domain. A wall block with a region may overlap fluid blocks: the
    /// fluid's sites where the wall keeps sites are left empty (the wall carves the fluid; any
    /// other overlap is refused, by bounding boxes). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<RegionSpec>,
    /// Wall blocks only: keep only the sites within this many spacings (≥ 1) of the region's
    /// surface, inside it: a shell of wall particles rather than a solid. Give at least a
    /// kernel support of thickness. Default: none (the whole region).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers: Option<u32>,
}

/// Energy added to the particles of a block that lie within `radius` of `centre`, shared in
/// proportion to their mass: each gains the specific internal energy `energy / M`, M the mass
/// of those particles, on top of the block's `internal_energy`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnergyInjectionSpec {
    /// The point, `dimension` entries, inside the block's box.
    pub centre: Vec<f64>,
    /// Radius of the region (> 0); at least one lattice point of the block must lie within it.
    pub radius: f64,
    /// Total energy added (> 0).
    pub energy: f64,
}

/// A radial initial velocity `speed·(x − centre)/|x − centre|`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadialVelocitySpec {
    /// The point, `dimension` entries.
    pub centre: Vec<f64>,
    /// Speed away from the centre (negative: towards it); finite.
    pub speed: f64,
}

/// An initial velocity field over a block.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum VelocityFieldSpec {
    /// The Taylor–Green vortex (Taylor & Green 1937) filling the block:
    /// `u = −U cos k(x − x0) sin k(y − y0)`, `v = U sin k(x − x0) cos k(y − y0)`, `k = 2π/L`,
    /// with (x0, y0) the block's lower corner and L its side. Needs `dimension` 2 and a square
    /// block.
    TaylorGreen {
        /// Velocity amplitude U (m/s, > 0).
        amplitude: f64,
    },
    /// Two shear layers for the Kelvin–Helmholtz instability (Robertson et al. 2010, McNally
    /// et al. 2012, with tanh layers): the middle half of the block (in y) moves at +Δv/2 along
    /// x, the rest at −Δv/2, `v_x = (Δv/2)[tanh((y − y1)/a) − tanh((y − y2)/a) − 1]` with y1, y2
    /// at a quarter and three quarters of the block's height; one mode is seeded everywhere,
    /// `v_y = A sin(2πn(x − x0)/L)`, L the block's width. Needs `dimension` 2; the block's
    /// density and pressure are uniform.
    ShearLayers {
        /// Δv between the streams (m/s, > 0).
        speed_difference: f64,
        /// Half-thickness a of each tanh layer (m, ≥ 0; 0 is a sharp interface).
        thickness: f64,
        /// Amplitude A of the seeded v_y (m/s, > 0).
        seed_amplitude: f64,
        /// Number n of wavelengths of the seed across the block (≥ 1). Default 1.
        #[serde(default = "one")]
        seed_modes: u32,
    },
}

fn one() -> u32 {
    1
}

/// What the particles of a block are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BlockKindSpec {
    /// Fluid particles, moved by the equations of motion.
    #[default]
    Fluid,
    /// A layer of fixed boundary particles (Adami et al. 2012): their velocity is the block's
    /// `velocity` at all times but their positions never change, so a moving wall slides along
    /// itself (a lid, a Couette plate), unless the block has a `motion`, which moves them.
    /// Give the layer at least a kernel support of thickness.
    Wall,
}

/// An axis-aligned box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower corner, `dimension` entries.
    pub min: Vec<f64>,
    /// Upper corner, `dimension` entries, each greater than the matching `min`.
    pub max: Vec<f64>,
}

/// End time and time-step control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Simulation end time (> 0).
    pub end: f64,
    /// Courant factor of the signal-velocity limit, in (0, 1]. Default: 0.3.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Factor of the acceleration limit `dt ≤ f·sqrt(h/|a|)`, in (0, 1]. Default: 0.25.
    #[serde(default = "default_acceleration_factor")]
    pub acceleration_factor: f64,
    /// Fixed time step, in (0, end]; when set, the CFL and acceleration limits are ignored.
    /// Default: none (adaptive step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Smallest allowed step, in (0, end); the run fails when the step falls below it.
    /// Default: end·1e-10.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_min: Option<f64>,
    /// Maximum number of steps before the run fails (≥ 1, and at most the server's limit).
    /// Default: 10000000.
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Wall-clock budget of the run in seconds (> 0): when it is spent, the run writes a
    /// checkpoint and stops "paused", to be continued (SWIFT's `max_run_time`). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_wall_seconds: Option<f64>,
}

/// What is recorded.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Simulation time between recorded particle frames (> 0); frames are also recorded at
    /// t = 0 and at the end. Default: end/20.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame_interval: Option<f64>,
    /// Simulation time between checkpoints (> 0), besides the server's wall-clock interval
    /// and the one before the end; each checkpoint lets the run resume bit for bit.
    /// Default: none (the wall-clock interval alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_interval: Option<f64>,
    /// Probes sampled during the run: points, lines, wave gauges and forces on wall bodies,
    /// recorded to the `/probes` topic. Default: none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<ProbeSpec>,
}

impl TimeSpec {
    /// The smallest allowed step: `dt_min`, or `end·1e-10` when the case gives none.
    pub fn resolved_dt_min(&self) -> f64 {
        self.dt_min.unwrap_or(self.end * DEFAULT_DT_MIN_FRACTION)
    }
}

/// The default `dt_min` as a fraction of `end`.
const DEFAULT_DT_MIN_FRACTION: f64 = 1e-10;

fn default_cfl() -> f64 {
    0.3
}
fn default_acceleration_factor() -> f64 {
    0.25
}
fn default_max_steps() -> u64 {
    10_000_000
}
