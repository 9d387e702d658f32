//! Wire types of the SPH numerics: kernel, smoothing length, density estimate, integrator.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// SPH numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SphSpec {
    /// Smoothing kernel. Default: `"cubic_spline"`.
    pub kernel: KernelSpec,
    /// Smoothing length factor η in `h = η·(m/ρ)^(1/dimension)`, in [0.5, 4]. Default per
    /// kernel: cubic_spline 1.2, quintic_spline 1.0, wendland_c2 1.3, wendland_c4 1.5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eta: Option<f64>,
    /// How the smoothing length evolves. Default: `"adaptive"`.
    pub smoothing_length: SmoothingSpec,
    /// Relative tolerance of the Newton–Raphson iteration for `h`, in (0, 0.1]. Default: 1e-6.
    pub h_tolerance: f64,
    /// How density is computed. Default: `"summation"`.
    pub density: DensitySpec,
    /// Normalise the summation density by the Shepard factor `Σ_b (m_b/ρ_b) W_ab`. Default:
    /// false.
    pub shepard: bool,
    /// Time integrator. Default: `"verlet_dkd"`.
    pub integrator: IntegratorSpec,
    /// δ-SPH density diffusion (Molteni & Colagrossi 2009; Antuono et al. 2010): the
    /// coefficient δ (dimensionless, in [0, 1], typically 0.1) of the term `δ·h·c0·ψ_ab` added
    /// to the continuity equation. Only with `density: "continuity"`. Default: none (no
    /// diffusion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta_sph: Option<f64>,
    /// Re-initialise the continuity density by a Shepard-normalised summation every k steps
    /// (k ≥ 1). Only with `density: "continuity"`. Default: none (never).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shepard_every: Option<u32>,
    /// XSPH (Monaghan 1989): particles move with `v_a + ε·Σ_b (m_b/ρ̄_ab)·v_ba·W_ab`; ε
    /// (dimensionless) in [0, 1], typically 0.5. Default: none (particles move with their
    /// velocity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xsph: Option<f64>,
    /// Particle shifting against the tensile instability of internal flows. Default: `"none"`.
    pub shifting: ShiftingSpec,
    /// How a liquid's pressure is found. Default: `"equation_of_state"`.
    pub pressure: PressureSpec,
    /// The float type of the pair loop's arithmetic. Default: `"f64"`.
    pub precision: PrecisionSpec,
}

impl Default for SphSpec {
    fn default() -> Self {
        SphSpec {
            kernel: KernelSpec::default(),
            eta: None,
            smoothing_length: SmoothingSpec::default(),
            h_tolerance: default_h_tolerance(),
            density: DensitySpec::default(),
            shepard: false,
            integrator: IntegratorSpec::default(),
            delta_sph: None,
            shepard_every: None,
            xsph: None,
            shifting: ShiftingSpec::default(),
            pressure: PressureSpec::default(),
            precision: PrecisionSpec::default(),
        }
    }
}

/// The float type of the pair loop's arithmetic: a trade of accuracy for speed
/// (docs/accuracy.md, "Precision").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PrecisionSpec {
    /// Everything in f64; results bit-identical on any thread count.
    #[default]
    F64,
    /// The pairs' arithmetic (kernel gradient, artificial viscosity, the contributions to the
    /// rates) in f32, from separations formed in f64; positions, time, the particles' state
    /// and the sums of the rates stay f64. Only for the plain pair loop: `smoothing_length`
    /// `"fixed"`, the equation-of-state pressure, no XSPH, shifting, physical viscosity,
    /// conductivity or switches (δ-SPH is allowed), and one h for every particle. Still
    /// deterministic on any thread count.
    Mixed,
}

/// Smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum KernelSpec {
    /// M4 cubic B-spline (Monaghan & Lattanzio 1985), support 2h.
    #[default]
    CubicSpline,
    /// M6 quintic B-spline, support 3h.
    QuinticSpline,
    /// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), support 2h.
    WendlandC2,
    /// Wendland C4 (Wendland 1995; Dehnen & Aly 2012), support 2h.
    WendlandC4,
}

impl KernelSpec {
    /// The η used when the case gives none.
    pub fn default_eta(self) -> f64 {
        match self {
            KernelSpec::CubicSpline => 1.2,
            KernelSpec::QuinticSpline => 1.0,
            KernelSpec::WendlandC2 => 1.3,
            KernelSpec::WendlandC4 => 1.5,
        }
    }
}

/// How the smoothing length evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingSpec {
    /// `h = η·(m/ρ)^(1/d)` solved together with the summation density, every step.
    #[default]
    Adaptive,
    /// `h` set from η at t = 0 and kept.
    Fixed,
}

/// How density is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DensitySpec {
    /// `ρ_a = Σ_b m_b W_ab`.
    #[default]
    Summation,
    /// The continuity equation `dρ_a/dt = Σ_b m_b v_ab·∇W_ab`, integrated in time.
    Continuity,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorSpec {
    /// Velocity Verlet in drift–kick–drift form (the lecture's scheme).
    #[default]
    VerletDkd,
    /// Leapfrog in kick–drift–kick form.
    LeapfrogKdk,
}

/// Particle regularisation against the tensile instability: keeps the particle distribution
/// regular where the flow stretches it. Needed in internal flows whose pressure falls to about
/// zero or below (Taylor–Green, lid-driven cavity); a free-surface flow under gravity (dam
/// break, tank) and wall-driven channel flows do without.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ShiftingSpec {
    /// No shifting.
    #[default]
    None,
    /// The transport-velocity formulation of Adami, Hu & Adams (2013), J. Comput. Phys. 241,
    /// 292: particles are advected with a velocity corrected by a background pressure, taken
    /// from the tait `background_pressure` (which must then be > 0).
    TransportVelocity,
}

/// How the pressure of a liquid is found.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PressureSpec {
    /// From the density, by the equation of state.
    #[default]
    EquationOfState,
    /// The entropically damped artificial compressibility scheme of Ramachandran & Puri
    /// (2019): the pressure is a particle variable evolved by `dp/dt = −ρ c0² ∇·v + ν_e ∇²p`,
    /// `ν_e = α c0 h / 8`, and each particle's pressure gradient takes out its neighbourhood's
    /// mean pressure. The tait equation of state then gives only ρ0 and c0. It keeps internal
    /// flows accurate where a density error on a distorted lattice would become a spurious
    /// pressure (the Taylor–Green vortex). Only with the tait equation of state.
    Edac {
        /// Damping coefficient α (dimensionless, in (0, 10]). Default: 0.5.
        #[serde(default = "default_edac_alpha")]
        alpha: f64,
    },
}

fn default_edac_alpha() -> f64 {
    0.5
}

fn default_h_tolerance() -> f64 {
    1e-6
}
