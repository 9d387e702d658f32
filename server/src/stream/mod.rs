//! Live streaming of a job's messages to WebSocket watchers.
//!
//! Each running job has a [`Hub`]: the statuses before step 0 and a bounded tail of the latest
//! messages (serialized once, shared by every watcher), and a broadcast channel for the live
//! ones. A watcher takes a snapshot and subscribes under the hub's lock, the same lock the
//! publisher holds while appending and sending, so it sees every step from 0 exactly once:
//! while the tail still holds step 0, from memory; later, the steps before the tail are read
//! from the job's `.partial` recording (flushed at least every 2 s) by a [`reader::catch_up`]
//! until the tail reaches back to the next step, which may take until the next flush. A
//! watcher that falls behind the live channel by more than its capacity gets a `lagged`
//! message and skips ahead; the job never waits for it.

mod decimate;
mod frames;
mod hub;
pub mod reader;
mod socket;

pub use decimate::Decimator;
pub use frames::Newest;
pub use hub::{Hub, Item, Kind, Start, Subscription};
pub use reader::{Event, Timed};
pub use socket::{send_followed, send_live, send_recorded, Live};
