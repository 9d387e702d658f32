//! Live streaming of a job's messages to WebSocket watchers.
//!
//! Each running job has a [`Hub`]: the history of every message it published (serialized once)
//! and a broadcast channel for the live ones. A watcher takes the history snapshot and
//! subscribes under the hub's lock, the same lock the publisher holds while appending and
//! sending, so it sees every step from 0 exactly once. A watcher that falls behind by more than
//! the channel's capacity gets a `lagged` message and skips ahead; the job never waits for it.

mod decimate;
mod hub;
mod socket;

pub use decimate::Decimator;
pub use hub::{Hub, Item, Kind, Subscription};
pub use socket::{send_live, send_recorded, Timed};
