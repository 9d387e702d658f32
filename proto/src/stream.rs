//! Stream messages: what a WebSocket watcher receives (one JSON object per text frame) and what
//! the MCAP recording stores on `/diagnostics` and `/status` (the same objects without `type`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::job::JobStatus;

/// A 3-vector; absent axes are 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
pub struct Vec3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl From<[f64; 3]> for Vec3 {
    fn from(v: [f64; 3]) -> Self {
        Vec3 {
            x: v[0],
            y: v[1],
            z: v[2],
        }
    }
}

/// The diagnostics of one step (schema `sph.Diagnostics`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(rename = "sph.Diagnostics")]
pub struct DiagnosticsRecord {
    /// Step number; 0 is the initial state.
    pub step: u64,
    /// Simulation time.
    pub t: f64,
    /// The time step that led to `t` (0 at step 0).
    pub dt: f64,
    pub kinetic_energy: f64,
    pub internal_energy: f64,
    pub potential_energy: f64,
    pub total_energy: f64,
    /// Total linear momentum.
    pub momentum: Vec3,
    /// Total angular momentum about the origin.
    pub angular_momentum: Vec3,
    pub mass: f64,
    /// Mean number of neighbours within a particle's support (itself included).
    pub mean_neighbours: f64,
    pub max_neighbours: u32,
}

impl DiagnosticsRecord {
    /// `(E − E_first) / max(|E_first|, |E|)`: the relative change of the total energy since
    /// `first`, measured against the larger end so a scene that starts with zero energy (a
    /// liquid at rest) still gives a relative figure; 0 when both are 0.
    pub fn energy_drift_since(&self, first: &DiagnosticsRecord) -> f64 {
        let scale = first.total_energy.abs().max(self.total_energy.abs());
        if scale == 0.0 {
            0.0
        } else {
            (self.total_energy - first.total_energy) / scale
        }
    }

    /// `|P − P_first|`, the change of the total linear momentum since `first`.
    pub fn momentum_change_since(&self, first: &DiagnosticsRecord) -> f64 {
        let (a, b) = (self.momentum, first.momentum);
        ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
    }
}

/// A status change of a job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StatusRecord {
    pub status: JobStatus,
    pub step: u64,
    pub t: f64,
    /// Why the job failed or was cancelled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// One WebSocket text frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum StreamMessage {
    Diagnostics(DiagnosticsRecord),
    Status(StatusRecord),
    /// A slow watcher missed `skipped` live messages (the recording did not).
    Lagged {
        skipped: u64,
    },
}
