//! `GET /v1/health` and `GET /v1/schema/case`.

use axum::extract::State;
use axum::Json;
use serde_json::{json, Value};

use crate::state::AppState;

/// 200 while serving, with the number of running and queued jobs.
pub async fn health(State(state): State<AppState>) -> Json<Value> {
    let (running, queued) = state.jobs.load();
    Json(json!({ "status": "ok", "running": running, "queued": queued }))
}

/// The JSON Schema of the case document.
pub async fn case_schema() -> Json<Value> {
    Json(sph_proto::case_schema())
}
