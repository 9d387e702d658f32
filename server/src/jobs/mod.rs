//! Jobs: the registry, the FIFO queue of run slots, the driver threads and the store on disk.

mod job;
mod manager;
mod queue;
mod runner;
pub mod store;

pub use job::Job;
pub use manager::{Manager, Settings};
pub use queue::{Pending, Queue, QueueFull};
pub use store::Store;
