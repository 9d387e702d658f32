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
        }
    }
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

fn default_h_tolerance() -> f64 {
    1e-6
}
