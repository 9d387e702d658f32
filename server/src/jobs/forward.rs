//! `Forward`: who else hears of a job's run besides its hub and `status.json`. A standalone
//! server has nobody; a cluster node forwards each message, checkpoint and the run's end to
//! JetStream (`cluster/mirror.rs`), in the order the run made them.

use sph_proto::{JobInfo, StreamMessage};
use sph_runner::checkpoint::Written;

pub trait Forward: Send + Sync + std::fmt::Debug {
    /// A stream message, as the hub got it (statuses, diagnostics, probes; not frames).
    fn message(&self, message: &StreamMessage);
    /// A checkpoint has been written (the recording is flushed up to its step).
    fn checkpoint(&self, written: &Written, t: f64);
    /// The run's thread has ended: its recording is final, or, when `info` is still running
    /// (suspended by a shutdown), a `.partial` synced up to the last checkpoint.
    fn ended(&self, info: &JobInfo);
}
