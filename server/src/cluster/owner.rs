//! `Owner`: who holds a job's claim, in `sph_owners`. Every change is a compare-and-set on the
//! entry's revision, so that of two nodes that both think they hold a job, one fails to write.

use serde::{Deserialize, Serialize};
use sph_proto::JobInfo;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Owner {
    /// The node holding the claim; none after a clean hand-back.
    pub node: Option<String>,
    /// How many claims the job has had: each new claim counts one more, and the files a
    /// claim writes for good (the recording) carry it.
    pub epoch: u64,
    /// The job's final info, once a claim completed it: it completes exactly once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub done: Option<JobInfo>,
}

impl Owner {
    pub fn to_bytes(&self) -> bytes::Bytes {
        serde_json::to_vec(self).unwrap_or_default().into()
    }

    pub fn from_bytes(bytes: &[u8]) -> Option<Owner> {
        serde_json::from_slice(bytes).ok()
    }
}
