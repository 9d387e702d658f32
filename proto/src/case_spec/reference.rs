//! Wire types of the reference (exact) solution a run is compared with.
//!
//! [`ReferenceOf`] is written once for both layers: on the wire its shock tube is a
//! [`ShockTubeSpec`] ([`ReferenceSpec`]); in a validated case it is [`crate::ShockTube`], whose
//! region is resolved ([`crate::Reference`]). Every other reference has the same shape before
//! and after validation, so the case keeps its spec struct.
//!
//! The variants' doc comments are the descriptions of the published JSON Schema; each variant's
//! object is inlined there (as a struct variant's would be), with the struct's own doc comment
//! left out of it.

use schemars::gen::SchemaGenerator;
use schemars::schema::Schema;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A reference as it travels on the wire.
pub type ReferenceSpec = ReferenceOf<ShockTubeSpec>;

/// An exact solution to compare the run with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[schemars(rename = "ReferenceSpec")]
pub enum ReferenceOf<Tube> {
    /// The exact solution of a Riemann problem (shock tube) along one axis.
    #[schemars(schema_with = "shock_tube_schema")]
    ShockTube(Tube),
    /// A liquid at rest under gravity (Adami et al. 2012's tank): `p = ρ0·|g|·(surface − z)`
    /// below the free surface, and no velocity.
    #[schemars(schema_with = "inline::<HydrostaticSpec>")]
    Hydrostatic(HydrostaticSpec),
    /// The collapse of a liquid column against a wall: the surge front `Z/a` against
    /// `T = t·sqrt(2|g|/a)`, measured by Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, 312.
    /// Needs `dimension` ≥ 2.
    #[schemars(schema_with = "inline::<DamBreakSpec>")]
    DamBreak(DamBreakSpec),
    /// Plane Poiseuille flow between plates at rest, started from rest by a body force: the
    /// series solution of Morris et al. (1997). The profile is the velocity along the flow as
    /// a function of the distance from the plate at the domain's lower face along `axis`.
    /// Needs `dimension` ≥ 2.
    #[schemars(schema_with = "inline::<PoiseuilleSpec>")]
    Poiseuille(PoiseuilleSpec),
    /// Plane Couette flow started from rest by the upper plate: the series solution
    /// `v(y, t) = V0·y/L + Σ 2V0(−1)ⁿ/(nπ)·sin(nπy/L)·exp(−n²π²νt/L²)`, y from the plate at
    /// rest at the domain's lower face along `axis`. Needs `dimension` ≥ 2.
    #[schemars(schema_with = "inline::<CouetteSpec>")]
    Couette(CouetteSpec),
    /// The decaying Taylor–Green vortex in the periodic unit box:
    /// `u = −U·e^{bt}·cos 2πx·sin 2πy`, `v = U·e^{bt}·sin 2πx·cos 2πy`, `b = −8π²/Re`. Needs
    /// `dimension` 2.
    #[schemars(schema_with = "inline::<TaylorGreenSpec>")]
    TaylorGreen(TaylorGreenSpec),
    /// The lid-driven square cavity: u on the vertical centre line against the table of Ghia,
    /// Ghia & Shin (1982), J. Comput. Phys. 48, 387, in units of the lid velocity. Needs
    /// `dimension` 2.
    #[schemars(schema_with = "inline::<LidDrivenCavitySpec>")]
    LidDrivenCavity(LidDrivenCavitySpec),
    /// The Sedov–Taylor point explosion in a cold uniform gas: the shock at
    /// `R = ξ0·(E·t²/ρ0)^(1/(d+2))`, ξ0 computed for the gas's gamma from the similarity
    /// solution, and the self-similar density profile behind it. Needs the ideal gas.
    #[schemars(schema_with = "inline::<SedovSpec>")]
    Sedov(SedovSpec),
    /// Noh's implosion (Noh 1987, J. Comput. Phys. 72, 78): cold gas streaming radially into
    /// `centre` at `speed` stagnates behind a shock moving out at `(γ−1)·speed/2`, with the
    /// density `ρ0·((γ+1)/(γ−1))^d` behind it (16 in 2D for γ = 5/3). Needs the ideal gas
    /// and `dimension` 2 or 3.
    #[schemars(schema_with = "inline::<NohSpec>")]
    Noh(NohSpec),
    /// The Kelvin–Helmholtz instability of a block's `shear_layers`: the growth rate of the
    /// seeded mode, fitted to `ln M(t)` over the linear phase (M the mode amplitude of McNally
    /// et al. 2012, measured on every output frame), against the linear rate of the tanh layer
    /// at the gas's sound speed (see `engine/src/reference/kelvin_helmholtz.rs`). Needs
    /// `dimension` 2, the ideal gas and a fluid block with a `shear_layers` velocity field.
    #[schemars(schema_with = "inline::<KelvinHelmholtzSpec>")]
    KelvinHelmholtz(KelvinHelmholtzSpec),
}

impl<Tube> ReferenceOf<Tube> {
    /// The same reference with its shock tube turned into a `T` by `f`; `None` when `f` gives
    /// none. Validation resolves the shock tube this way and keeps every other variant.
    pub fn try_map_shock_tube<T>(
        self,
        f: impl FnOnce(Tube) -> Option<T>,
    ) -> Option<ReferenceOf<T>> {
        Some(match self {
            Self::ShockTube(tube) => ReferenceOf::ShockTube(f(tube)?),
            Self::Hydrostatic(r) => ReferenceOf::Hydrostatic(r),
            Self::DamBreak(r) => ReferenceOf::DamBreak(r),
            Self::Poiseuille(r) => ReferenceOf::Poiseuille(r),
            Self::Couette(r) => ReferenceOf::Couette(r),
            Self::TaylorGreen(r) => ReferenceOf::TaylorGreen(r),
            Self::LidDrivenCavity(r) => ReferenceOf::LidDrivenCavity(r),
            Self::Sedov(r) => ReferenceOf::Sedov(r),
            Self::Noh(r) => ReferenceOf::Noh(r),
            Self::KelvinHelmholtz(r) => ReferenceOf::KelvinHelmholtz(r),
        })
    }
}

/// `T`'s object in place, as a struct variant's would be, without `T`'s own doc comment (the
/// variant's describes it).
fn inline<T: JsonSchema>(generator: &mut SchemaGenerator) -> Schema {
    let mut schema = T::json_schema(generator);
    if let Schema::Object(object) = &mut schema {
        object.metadata = None;
    }
    schema
}

/// The shock tube's object on the wire, whatever `Tube` the enum is instantiated with (only the
/// wire's [`ReferenceSpec`] has a schema).
fn shock_tube_schema(generator: &mut SchemaGenerator) -> Schema {
    inline::<ShockTubeSpec>(generator)
}

/// A Riemann problem along one axis, as the case states it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShockTubeSpec {
    /// Initial position of the diaphragm along `axis`, strictly inside the domain.
    pub diaphragm: f64,
    /// The axis of the tube, less than `dimension`. Default: 0.
    #[serde(default)]
    pub axis: usize,
    /// State on the low side of the diaphragm.
    pub left: RiemannStateSpec,
    /// State on the high side of the diaphragm.
    pub right: RiemannStateSpec,
    /// Interval `[from, to]` along `axis` over which errors are measured, inside the
    /// domain. Default: the domain along `axis`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<[f64; 2]>,
}

/// A uniform gas state on one side of a Riemann problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RiemannStateSpec {
    /// Density (> 0).
    pub density: f64,
    /// Velocity along the tube axis. Default: 0.
    #[serde(default)]
    pub velocity: f64,
    /// Pressure (> 0).
    pub pressure: f64,
}

/// The tank at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticSpec {
    /// Height of the free surface along `axis` (m), inside the domain.
    pub surface: f64,
    /// The vertical axis (gravity along −axis), less than `dimension`.
    pub axis: usize,
}

/// The collapsing column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DamBreakSpec {
    /// Initial width a of the column (m, > 0), from the wall it stands against.
    pub column_width: f64,
    /// Initial height of the column (m, > 0); Martin & Moyce's columns are 2a high.
    pub column_height: f64,
}

/// Plane Poiseuille flow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoiseuilleSpec {
    /// The body force per unit mass F driving the flow (m/s², not 0), as given in
    /// `physics.gravity` along the flow.
    pub body_force: f64,
    /// Distance L between the plates (m, > 0).
    pub width: f64,
    /// The axis across the channel (normal to the plates), less than `dimension`.
    pub axis: usize,
}

/// Plane Couette flow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CouetteSpec {
    /// Velocity V0 of the moving plate along the flow (m/s, not 0).
    pub wall_velocity: f64,
    /// Distance L between the plates (m, > 0).
    pub width: f64,
    /// The axis across the channel (normal to the plates), less than `dimension`.
    pub axis: usize,
}

/// The decaying Taylor–Green vortex.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TaylorGreenSpec {
    /// Initial velocity amplitude U (m/s, > 0).
    pub u0: f64,
    /// Reynolds number Re (> 0).
    pub reynolds: f64,
}

/// The lid-driven cavity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LidDrivenCavitySpec {
    /// Reynolds number Re (> 0); Ghia et al. tabulate Re = 100 to 10000.
    pub reynolds: f64,
    /// Velocity of the lid along the x axis (m/s, not 0).
    pub lid_velocity: f64,
}

/// The Sedov–Taylor point explosion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SedovSpec {
    /// The energy E released (> 0), as given in the block's `energy_injection`.
    pub energy: f64,
    /// Density ρ0 of the undisturbed gas (> 0).
    pub density: f64,
    /// The point of the explosion, `dimension` entries, inside the domain.
    pub centre: Vec<f64>,
}

/// Noh's implosion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NohSpec {
    /// Inflow speed (> 0), as given (negative) in the block's `radial_velocity`.
    pub speed: f64,
    /// Initial density ρ0 (> 0).
    pub density: f64,
    /// The point the gas converges on, `dimension` entries, inside the domain.
    pub centre: Vec<f64>,
}

/// The Kelvin–Helmholtz instability's growth rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct KelvinHelmholtzSpec {
    /// The linear phase `[t0, t1]` (s), 0 ≤ t0 < t1 ≤ `time.end`: after the start-up
    /// transient, before saturation.
    pub linear_phase: [f64; 2],
}
