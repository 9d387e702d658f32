//! Control notices on core NATS (`sph.control.cancel.{id}`, `sph.control.delete.{id}`): a
//! cancel reaches the node running the job at once, a delete every node holding a copy.

use std::future::Future;
use std::sync::Arc;

use futures_util::StreamExt;

use super::{names, Cluster};

pub async fn listen(cluster: Arc<Cluster>) -> anyhow::Result<impl Future<Output = ()>> {
    let mut notices = cluster
        .client
        .subscribe(names::CONTROL)
        .await
        .map_err(|e| anyhow::anyhow!("subscribing to {}: {e}", names::CONTROL))?;
    Ok(async move {
        while let Some(notice) = notices.next().await {
            let subject = notice.subject.as_str();
            let manager = Arc::clone(&cluster.manager);
            if let Some(id) = subject.strip_prefix("sph.control.cancel.") {
                let id = id.to_string();
                if manager.get(&id).is_ok_and(|j| !j.status().is_terminal()) {
                    let _ = tokio::task::spawn_blocking(move || manager.cancel(&id)).await;
                }
            } else if let Some(id) = subject.strip_prefix("sph.control.delete.") {
                let id = id.to_string();
                if manager.get(&id).is_ok_and(|j| j.status().is_terminal()) {
                    let _ = tokio::task::spawn_blocking(move || manager.forget(&id)).await;
                }
            }
        }
    })
}
