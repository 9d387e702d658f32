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
