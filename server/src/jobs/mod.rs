//! Jobs: the registry, the FIFO queue of run slots, the driver threads, the store on disk, and
//! the runs that start from a checkpoint (`continuation.rs`).

mod continuation;
mod forward;
mod job;
mod manager;
mod queue;
mod runner;
pub mod store;

pub use forward::Forward;
pub use job::{apply_status, Job};
pub use manager::{queued_info, queued_status, Manager, Settings};
pub use queue::{Pending, Queue, QueueFull};
pub use store::Store;
