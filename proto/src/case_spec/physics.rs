//! Wire types of the physical model: equation of state, viscosity, conductivity, gravity,
//! walls.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The physical model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsSpec {
    /// Equation of state. Default: `{"ideal_gas": {"gamma": 1.4}}`.
    pub eos: EosSpec,
    /// Artificial viscosity. Default: `{"monaghan1997": {"alpha": 1.0, "beta": 2.0}}` (for
    /// liquids, `{"monaghan1992": {"alpha": 0.1, "beta": 0}}` is the usual free-surface choice).
    pub viscosity: ViscositySpec,
    /// A switch that gives every particle its own viscosity coefficient α, raised by
    /// compression and decaying elsewhere; the viscosity's `alpha` is then the ceiling and the
    /// value at t = 0. Only with `monaghan1992` or `monaghan1997`. Default: `"none"`.
    pub viscosity_switch: ViscositySwitchSpec,
    /// Artificial thermal conductivity. Default: `{"price2008": {"alpha_u": 1.0}}` with the
    /// ideal gas; `"none"` with the tait equation of state, which has no energy equation (any
    /// other value is refused there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conductivity: Option<ConductivitySpec>,
    /// A switch that gives every particle its own conductivity coefficient α_u, raised where
    /// the internal energy has a kink (a contact) and decaying elsewhere; the conductivity's
    /// `alpha_u` is then the ceiling and the value at t = 0. Only with a conductivity.
    /// Default: `"none"`.
    pub conductivity_switch: ConductivitySwitchSpec,
    /// Physical (laminar) viscosity of the fluid. Default: `"none"`.
    pub physical_viscosity: PhysicalViscositySpec,
    /// Uniform gravitational acceleration (m/s²), `dimension` entries. Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Vec<f64>>,
    /// The boundary condition of solid walls (wall blocks and `"solid"` axes). Default:
    /// `{"slip": "no_slip"}`.
    pub wall: WallSpec,
    /// A hint for the largest speed the flow reaches (m/s, > 0), used to derive the tait sound
    /// speed `c0` and to check a given one: the expected maximum speed is the largest of this,
    /// `sqrt(2·|g|·H)` (H: how far the highest fluid can fall) and the largest block velocity.
    /// Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expected_max_speed: Option<f64>,
}

/// Equation of state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum EosSpec {
    /// Ideal gas, `p = (γ − 1)·ρ·u`.
    IdealGas {
        /// Adiabatic index γ (> 1). Default: 1.4.
        #[serde(default = "default_gamma")]
        gamma: f64,
    },
    /// Tait/Cole equation of state of a weakly compressible liquid (Monaghan 1994; Batchelor
    /// 1967): `p = B·((ρ/ρ0)^γ − 1) + background_pressure`, `B = ρ0·c0²/γ`. Blocks then give
    /// `density` only: the pressure follows from it. There is no energy equation.
    Tait {
        /// Reference (rest) density ρ0 (kg/m³, > 0).
        rho0: f64,
        /// Reference sound speed c0 (m/s, > 0). Default: derived, 10 × the expected maximum
        /// speed (see `physics.expected_max_speed`), so that density varies by about 1 %. A
        /// given c0 below that gives a warning.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        c0: Option<f64>,
        /// Exponent γ (> 1). Default: 7.
        #[serde(default = "default_tait_gamma")]
        gamma: f64,
        /// Background pressure p_b (Pa, ≥ 0) added to every pressure (Adami et al. 2012's χ);
        /// with `sph.shifting: "transport_velocity"` it is also the background pressure of the
        /// transport velocity (Adami et al. 2013) and must be > 0. Default: 0.
        #[serde(default)]
        background_pressure: f64,
    },
}

impl Default for EosSpec {
    fn default() -> Self {
        EosSpec::IdealGas {
            gamma: default_gamma(),
        }
    }
}

/// Artificial viscosity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ViscositySpec {
    /// No artificial viscosity.
    None,
    /// Monaghan (1992), Annu. Rev. Astron. Astrophys. 30, 543: the classic `Π_ab` with linear
    /// (α) and quadratic (β) terms.
    Monaghan1992 {
        /// Linear coefficient α (≥ 0). Default: 1.0.
        #[serde(default = "default_alpha")]
        alpha: f64,
        /// Quadratic coefficient β (≥ 0). Default: 2.0.
        #[serde(default = "default_beta")]
        beta: f64,
        /// Softening ε of `h²/(r² + ε h²)` (> 0). Default: 0.01.
        #[serde(default = "default_epsilon")]
        epsilon: f64,
    },
    /// Cleary (1998), Appl. Math. Model. 22, 981: viscosity for low-speed flows.
    Cleary1998 {
        /// Coefficient α (≥ 0). Default: 1.0.
        #[serde(default = "default_alpha")]
        alpha: f64,
        /// Softening ε of `h²/(r² + ε h²)` (> 0). Default: 0.01.
        #[serde(default = "default_epsilon")]
        epsilon: f64,
    },
    /// Monaghan (1997), J. Comput. Phys. 136, 298: the Riemann-solver-like signal-velocity
    /// form.
    Monaghan1997 {
        /// Coefficient α (≥ 0). Default: 1.0.
        #[serde(default = "default_alpha")]
        alpha: f64,
        /// Coefficient β of the signal velocity (≥ 0). Default: 2.0.
        #[serde(default = "default_beta")]
        beta: f64,
    },
}

impl Default for ViscositySpec {
    fn default() -> Self {
        ViscositySpec::Monaghan1997 {
            alpha: default_alpha(),
            beta: default_beta(),
        }
    }
}

/// Artificial-viscosity switch.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ViscositySwitchSpec {
    /// The viscosity's α everywhere.
    #[default]
    None,
    /// Morris & Monaghan (1997), J. Comput. Phys. 136, 41, with the source bounded as in
    /// Rosswog et al. (2000): `dα/dt = −(α − alpha_min)·decay·c/h + max(−∇·v, 0)·(α_max − α)`,
    /// α_max the viscosity's `alpha`.
    MorrisMonaghan1997 {
        /// The floor α decays to (≥ 0, ≤ the viscosity's `alpha`). Default: 0.1.
        #[serde(default = "default_alpha_min")]
        alpha_min: f64,
        /// σ of the decay time `τ = h/(σ·c)` (> 0). Default: 0.1.
        #[serde(default = "default_decay")]
        decay: f64,
    },
}

/// Artificial-conductivity switch.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ConductivitySwitchSpec {
    /// The conductivity's α_u everywhere.
    #[default]
    None,
    /// Price (2008), J. Comput. Phys. 227, 10040, §4.2, with the source bounded like the
    /// viscosity switch's: `dα_u/dt = −(α_u − alpha_u_min)·decay·c/h + h·|∇²u|/sqrt(u)·(α_u,max
    /// − α_u)`, α_u,max the conductivity's `alpha_u`.
    Price2008 {
        /// The floor α_u decays to (≥ 0, ≤ the conductivity's `alpha_u`). Default: 0.
        #[serde(default)]
        alpha_u_min: f64,
        /// σ of the decay time `τ = h/(σ·c)` (> 0). Default: 0.1.
        #[serde(default = "default_decay")]
        decay: f64,
    },
}

/// Artificial thermal conductivity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ConductivitySpec {
    /// No artificial conductivity.
    None,
    /// Price (2008), J. Comput. Phys. 227, 10040: conductivity with the pressure signal
    /// velocity.
    Price2008 {
        /// Coefficient α_u (≥ 0). Default: 1.0.
        #[serde(default = "default_alpha")]
        alpha_u: f64,
    },
}

impl Default for ConductivitySpec {
    fn default() -> Self {
        ConductivitySpec::Price2008 {
            alpha_u: default_alpha(),
        }
    }
}

/// Physical (laminar) viscosity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PhysicalViscositySpec {
    /// An inviscid fluid.
    #[default]
    None,
    /// Morris, Fox & Zhu (1997), J. Comput. Phys. 136, 214: the laminar viscous term
    /// `ν∇²v` for a constant kinematic viscosity.
    Morris1997 {
        /// Kinematic viscosity ν (m²/s, > 0).
        nu: f64,
    },
}

/// Solid walls: wall blocks and the layers of `"solid"` axes, as boundary particles with the
/// generalised wall condition of Adami, Hu & Adams (2012), J. Comput. Phys. 231, 7057: the
/// pressure extrapolated from the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct WallSpec {
    /// The tangential condition at walls. Default: `"no_slip"`.
    pub slip: WallSlipSpec,
}

/// The tangential condition at solid walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WallSlipSpec {
    /// The fluid's velocity at the wall is the wall's (its prescribed velocity, zero for a wall
    /// at rest): the viscous terms see the wall particles with a velocity extrapolated so.
    #[default]
    NoSlip,
    /// No tangential stress: the viscous terms do not act between fluid and wall.
    FreeSlip,
}

fn default_gamma() -> f64 {
    1.4
}
fn default_tait_gamma() -> f64 {
    7.0
}
fn default_alpha() -> f64 {
    1.0
}
fn default_beta() -> f64 {
    2.0
}
fn default_alpha_min() -> f64 {
    0.1
}
fn default_decay() -> f64 {
    0.1
}
fn default_epsilon() -> f64 {
    0.01
}
