//! The nodes of a cluster of sphd (`GET /v1/nodes`, `sph nodes`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One sphd node as it last reported itself (every second, to the cluster's `sph_nodes`
/// bucket; a node silent for longer than its lease is gone).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct NodeInfo {
    /// The node's name (`--node-name`, or one made up at its start).
    pub id: String,
    /// The address its API listens on.
    pub address: String,
    /// How many jobs it runs at once (`--max-jobs`).
    pub slots: u32,
    /// The ids of the jobs it runs now.
    pub running: Vec<String>,
    /// RFC 3339 time of its start.
    pub started: String,
    /// RFC 3339 time of its latest heartbeat.
    pub heartbeat: String,
}

/// `GET /v1/nodes`: every live node, by id.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct NodeList {
    /// Whether this server is a node of a cluster; a standalone one lists only itself.
    pub cluster: bool,
    pub nodes: Vec<NodeInfo>,
}
