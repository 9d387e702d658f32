//! A finished job of the cluster as a local one: its record, case and recording fetched into
//! this node's data directory once, so that every read of a finished job (`/recording`,
//! `/replay`, `/diagnostics`, `/frames`, `/export`, `/reference`) is served by the same code
//! on every node.

use std::sync::Arc;

use super::{files, names, Cluster, Owner};
use crate::error::ApiError;
use crate::jobs::Job;

impl Cluster {
    /// The job, local: running here, or finished and fetched. 409 for a job queued or running
    /// on another node.
    pub async fn local_job(&self, id: &str) -> Result<Arc<Job>, ApiError> {
        let local = self.manager.get(id).ok();
        if let Some(job) = local.as_ref().filter(|j| !j.status().is_terminal()) {
            return Ok(Arc::clone(job));
        }
        let info = self.info(id).await?;
        if let Some(job) = local {
            let mine = job.info();
            if mine.status == info.status && mine.step == info.step {
                return Ok(job);
            }
            // A stale copy: a run this node lost to another (fenced) ended otherwise.
            self.manager.forget(id);
        }
        if !info.status.is_terminal() {
            return Err(ApiError::Conflict(format!(
                "job {id} is {} on another node: its files are served once it has finished",
                info.status.as_str()
            )));
        }
        let _one = self.localizing.lock().await;
        if let Ok(job) = self.manager.get(id) {
            return Ok(job);
        }
        let fetch = async {
            let store = self.manager.store().clone();
            let case_json = files::get_text(&self.files, &names::case_file(id))
                .await?
                .unwrap_or_default();
            let _ = std::fs::remove_dir_all(store.dir(id));
            store.create(&info, &case_json)?;
            let owner = self
                .owners
                .get(id)
                .await?
                .and_then(|o| Owner::from_bytes(&o));
            if let Some(owner) = owner.filter(|o| o.done.is_some()) {
                let name = names::recording_file(id, owner.epoch);
                files::get(&self.files, &name, &store.recording(id)).await?;
            }
            anyhow::Ok(())
        };
        fetch.await.map_err(ApiError::Internal)?;
        Ok(self.manager.insert_finished(info))
    }
}
