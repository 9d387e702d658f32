//! Wire types of the physical model: equation of state, viscosity, conductivity, gravity.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The physical model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsSpec {
    /// Equation of state. Default: `{"ideal_gas": {"gamma": 1.4}}`.
    pub eos: EosSpec,
    /// Artificial viscosity. Default: `{"monaghan1997": {"alpha": 1.0, "beta": 2.0}}`.
    pub viscosity: ViscositySpec,
    /// Artificial thermal conductivity. Default: `{"price2008": {"alpha_u": 1.0}}`.
    pub conductivity: ConductivitySpec,
    /// Uniform gravitational acceleration, `dimension` entries. Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Vec<f64>>,
}

/// Equation of state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum EosSpec {
    /// Ideal gas, `p = (γ − 1)·ρ·u`.
    IdealGas {
        /// Adiabatic index γ (> 1). Default: 1.4.
        #[serde(default = "default_gamma")]
        gamma: f64,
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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

/// Artificial thermal conductivity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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

fn default_gamma() -> f64 {
    1.4
}
fn default_alpha() -> f64 {
    1.0
}
fn default_beta() -> f64 {
    2.0
}
fn default_epsilon() -> f64 {
    0.01
}
