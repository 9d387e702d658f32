//! `sph-proto`: the wire types of the SPH service and their validation.
//!
//! A case arrives as JSON ([`CaseSpec`] and friends, with serde defaults and unknown keys
//! rejected), and is validated once into a [`Case`] whose invariants hold by construction:
//! finite numbers, vectors of `dimension` entries, non-empty boxes inside the domain and
//! apart from each other, whole lattices, a particle count within [`Limits`], every default
//! resolved. The case keeps the wire type of every part that validation only checks (an
//! [`EosSpec`], a [`KernelSpec`], …), so each concept has one type. The crate knows nothing of
//! the engine, HTTP or tokio.
//!
//! ```
//! use sph_proto::{parse_case, Limits};
//! let json = r#"{
//!   "name": "tiny", "dimension": 1,
//!   "domain": { "min": [0.0], "max": [1.0], "boundaries": ["periodic"] },
//!   "particles": [{ "box": { "min": [0.0], "max": [1.0] }, "spacing": 0.1,
//!                   "density": 1.0, "pressure": 1.0 }],
//!   "time": { "end": 0.1 }
//! }"#;
//! let case = parse_case(json, &Limits::default()).unwrap();
//! assert_eq!(case.particle_count(), 10);
//! assert_eq!(case.sph.eta, 1.2); // the cubic spline's default
//! ```
//!
//! Liquids use the tait equation of state: blocks then give `density` only, walls are blocks
//! of `"kind": "wall"` (or `"solid"` axes), and the sound speed `c0`, when not given, is
//! derived from the flow's expected maximum speed ([`Case::sound_speed`]). Advice that does
//! not make a case invalid, such as a given `c0` too small for the flow, is in
//! [`Case::warnings`]:
//!
//! ```
//! use sph_proto::{parse_case, Limits};
//! let json = r#"{
//!   "name": "column", "dimension": 1,
//!   "domain": { "min": [0.0], "max": [1.0], "boundaries": ["solid"] },
//!   "particles": [{ "box": { "min": [0.0], "max": [0.5] }, "spacing": 0.01,
//!                   "density": 1000.0, "hydrostatic": true }],
//!   "physics": { "eos": { "tait": { "rho0": 1000.0, "c0": 20.0 } }, "gravity": [-9.81] },
//!   "time": { "end": 1.0 }
//! }"#;
//! let case = parse_case(json, &Limits::default()).unwrap();
//! // A free fall of 0.5 m reaches sqrt(2·9.81·0.5) = 3.13 m/s: c0 should be ≥ 31.3.
//! assert!((case.expected_max_speed() - 3.132).abs() < 1e-3);
//! assert_eq!(case.warnings()[0].pointer, "/physics/eos/tait/c0");
//! ```
//!
//! Errors carry RFC 6901 pointers: [`CaseError::Json`] for text that does not have the
//! case's shape (a server's 400), [`CaseError::Invalid`] with every problem for values that
//! are not acceptable (422); [`CaseError::errors`] lists them as `{pointer, detail}`.

mod case;
mod case_spec;
mod error;
mod job;
pub mod mcap_layout;
mod node;
mod numbers;
mod probe_record;
mod region;
mod schema;
mod stream;
mod validate;

pub use case::{
    Block, Case, Limits, Output, Physics, Probe, ProbeKind, Reference, ShockTube, Sph, Thermo,
};
pub use case_spec::{AngleSpec, MotionSpec, RotationSpec, TranslationSpec};
pub use case_spec::{
    BlockKindSpec, BlockSpec, BoundarySpec, BoxSpec, CaseSpec, ConductivitySpec,
    ConductivitySwitchSpec, CylinderSpec, DensitySpec, DomainSpec, EnergyInjectionSpec, EosSpec,
    GeometryFileSpec, InitialStateSpec, IntegratorSpec, KernelSpec, MeshSpec, OutputSpec,
    PhysicalViscositySpec, PhysicsSpec, PolygonSpec, PrecisionSpec, PressureSpec,
    RadialVelocitySpec, ReferenceSpec, RegionSpec, RiemannStateSpec, ShiftingSpec, SmoothingSpec,
    SphSpec, SphereSpec, TimeSpec, VelocityFieldSpec, ViscositySpec, ViscositySwitchSpec,
    WallSlipSpec, WallSpec,
};
pub use case_spec::{
    CouetteSpec, DamBreakSpec, HydrostaticSpec, KelvinHelmholtzSpec, LidDrivenCavitySpec, NohSpec,
    PoiseuilleSpec, ReferenceOf, SedovSpec, ShockTubeSpec, TaylorGreenSpec,
};
pub use case_spec::{ForceProbeSpec, LineProbeSpec, PointProbeSpec, ProbeSpec, WaveGaugeSpec};
pub use error::{CaseError, FieldError, ValidationErrors};
pub use job::{CheckpointInfo, JobInfo, JobList, JobStatus, Resumed};
pub use node::{NodeInfo, NodeList};
pub use probe_record::{PointReading, ProbeReading, ProbeSample, ProbesRecord};
pub use region::{Mesh, Region};
pub use schema::{case_schema, case_schema_text};
pub use stream::{DiagnosticsRecord, FrameRecord, StatusRecord, StreamMessage, Vec3};
pub use validate::probes::solid_face_names;
pub use validate::validate_case;

/// Parses case JSON into its wire form, without validating the values.
///
/// Fails with [`CaseError::Json`] on a syntax error, a mistyped value, a missing required key
/// or an unknown key, pointing at where serde stopped.
pub fn parse_case_spec(json: &str) -> Result<CaseSpec, CaseError> {
    let mut de = serde_json::Deserializer::from_str(json);
    let spec: CaseSpec = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let detail = e.inner().to_string();
        CaseError::Json {
            pointer: error::pointer_of(e.path(), &detail),
            detail,
        }
    })?;
    // Trailing characters after the document are a syntax error too.
    de.end().map_err(|e| CaseError::Json {
        pointer: String::new(),
        detail: e.to_string(),
    })?;
    Ok(spec)
}

/// Parses and validates case JSON: the entry point of the CLI and the server.
pub fn parse_case(json: &str, limits: &Limits) -> Result<Case, CaseError> {
    let spec = parse_case_spec(json)?;
    Ok(validate_case(&spec, limits)?)
}
