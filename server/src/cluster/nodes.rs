//! Heartbeats: each node puts its [`NodeInfo`] in `sph_nodes` every second; entries expire
//! after the lease, so the bucket lists the live nodes.

use std::sync::Arc;
use std::time::Duration;

use sph_proto::{NodeInfo, NodeList};

use super::Cluster;
use crate::error::ApiError;
use crate::ids::now_rfc3339;

const EVERY: Duration = Duration::from_secs(1);

pub async fn heartbeats(cluster: Arc<Cluster>) {
    loop {
        tokio::time::sleep(EVERY).await;
        if cluster.is_leaving() && cluster.manager.active().is_empty() {
            return;
        }
        heartbeat_once(&cluster).await;
    }
}

pub async fn heartbeat_once(cluster: &Cluster) {
    let info = cluster.node_info();
    let bytes: bytes::Bytes = serde_json::to_vec(&info).unwrap_or_default().into();
    if let Err(e) = cluster.nodes.put(&cluster.node, bytes).await {
        tracing::debug!(error = %e, "heartbeat not written");
    }
}

impl Cluster {
    /// This node as it reports itself now.
    pub fn node_info(&self) -> NodeInfo {
        let mut running: Vec<String> = self
            .manager
            .active()
            .into_iter()
            .map(|j| j.id.clone())
            .collect();
        running.sort();
        NodeInfo {
            id: self.node.clone(),
            address: self.address.clone(),
            slots: self.manager.settings().max_jobs as u32,
            running,
            started: self.started.clone(),
            heartbeat: now_rfc3339(),
        }
    }

    /// `GET /v1/nodes`: every node whose heartbeat is younger than the lease.
    pub async fn node_list(&self) -> Result<NodeList, ApiError> {
        let keys = super::names::keys(&self.nodes).await.map_err(|e| {
            ApiError::Busy(format!("the cluster's NATS server did not answer: {e:#}"))
        })?;
        let mut nodes = Vec::with_capacity(keys.len());
        for key in keys {
            if let Ok(Some(value)) = self.nodes.get(&key).await {
                if let Ok(node) = serde_json::from_slice::<NodeInfo>(&value) {
                    nodes.push(node);
                }
            }
        }
        nodes.sort_by(|a, b| a.id.cmp(&b.id));
        Ok(NodeList {
            cluster: true,
            nodes,
        })
    }
}
