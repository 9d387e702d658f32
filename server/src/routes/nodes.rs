//! `GET /v1/nodes`: the nodes of the cluster, their slots, running jobs and last heartbeat;
//! a standalone server lists itself.

use axum::extract::State;
use axum::Json;
use sph_proto::{JobStatus, NodeInfo, NodeList};

use crate::error::ApiError;
use crate::state::AppState;

pub async fn list(State(state): State<AppState>) -> Result<Json<NodeList>, ApiError> {
    if let Some(cluster) = &state.cluster {
        return Ok(Json(cluster.node_list().await?));
    }
    let now = crate::ids::now_rfc3339();
    // Running, not merely unfinished: a job waiting for a slot holds none.
    let mut running: Vec<String> = state
        .jobs
        .active()
        .iter()
        .filter(|j| j.status() == JobStatus::Running)
        .map(|j| j.id.clone())
        .collect();
    running.sort();
    Ok(Json(NodeList {
        cluster: false,
        nodes: vec![NodeInfo {
            id: "standalone".into(),
            address: state.address.clone(),
            slots: state.jobs.settings().max_jobs as u32,
            running,
            started: state.started.clone(),
            heartbeat: now,
        }],
    }))
}
