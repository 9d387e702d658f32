//! The per-job hub: message history plus a broadcast channel, updated under one lock.

use std::sync::Mutex;

use axum::extract::ws::Utf8Bytes;
use sph_proto::StreamMessage;
use tokio::sync::broadcast;

/// What an [`Item`] is, for decimation and for knowing when a stream ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Diagnostics { step: u64 },
    Status { terminal: bool },
    Lagged,
}

/// One stream message, serialized once and shared by every watcher.
#[derive(Debug, Clone)]
pub struct Item {
    pub kind: Kind,
    /// The JSON text frame.
    pub text: Utf8Bytes,
}

impl Item {
    pub fn new(message: &StreamMessage) -> Item {
        let kind = match message {
            StreamMessage::Diagnostics(d) => Kind::Diagnostics { step: d.step },
            StreamMessage::Status(s) => Kind::Status {
                terminal: s.status.is_terminal(),
            },
            StreamMessage::Lagged { .. } => Kind::Lagged,
        };
        // Plain data with finite numbers serializes; a NaN would become `null`, not an error.
        let text = serde_json::to_string(message).unwrap_or_else(|_| "{}".into());
        Item {
            kind,
            text: text.into(),
        }
    }

    pub fn is_terminal(&self) -> bool {
        self.kind == Kind::Status { terminal: true }
    }
}

/// What a watcher starts from: everything so far, then the live receiver (`None` when the job
/// has already published its terminal status, which is then the last item of `history`).
#[derive(Debug)]
pub struct Subscription {
    pub history: Vec<Item>,
    pub live: Option<broadcast::Receiver<Item>>,
}

#[derive(Debug, Default)]
struct State {
    history: Vec<Item>,
    finished: bool,
}

/// A job's messages: history and live channel.
#[derive(Debug)]
pub struct Hub {
    state: Mutex<State>,
    live: broadcast::Sender<Item>,
}

impl Hub {
    /// A hub whose live channel keeps `capacity` messages for each slow watcher.
    pub fn new(capacity: usize) -> Hub {
        Hub {
            state: Mutex::default(),
            live: broadcast::channel(capacity.max(1)).0,
        }
    }

    /// Appends `message` to the history and sends it to the watchers; never blocks on them.
    /// Nothing is published after a terminal status.
    pub fn publish(&self, message: &StreamMessage) {
        let item = Item::new(message);
        let mut state = self.lock();
        if state.finished {
            return;
        }
        state.finished = item.is_terminal();
        state.history.push(item.clone());
        // An error only means that nobody is watching right now.
        let _ = self.live.send(item);
    }

    /// The history so far and a receiver of everything published after it.
    pub fn subscribe(&self) -> Subscription {
        let state = self.lock();
        Subscription {
            history: state.history.clone(),
            live: (!state.finished).then(|| self.live.subscribe()),
        }
    }

    /// The diagnostics published so far.
    pub fn diagnostics(&self) -> Vec<Item> {
        let state = self.lock();
        state
            .history
            .iter()
            .filter(|i| matches!(i.kind, Kind::Diagnostics { .. }))
            .cloned()
            .collect()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        // The state stays consistent even if a holder panicked: every update is one push.
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use sph_proto::{DiagnosticsRecord, JobStatus, StatusRecord, Vec3};

    pub(crate) fn diag(step: u64) -> StreamMessage {
        StreamMessage::Diagnostics(DiagnosticsRecord {
            step,
            t: step as f64 * 0.1,
            dt: 0.1,
            kinetic_energy: 0.0,
            internal_energy: 1.0,
            potential_energy: 0.0,
            total_energy: 1.0,
            momentum: Vec3::default(),
            angular_momentum: Vec3::default(),
            mass: 1.0,
            mean_neighbours: 4.0,
            max_neighbours: 5,
        })
    }

    pub(crate) fn status(status: JobStatus) -> StreamMessage {
        StreamMessage::Status(StatusRecord {
            status,
            step: 0,
            t: 0.0,
            error: None,
        })
    }

    fn step_of(item: &Item) -> Option<u64> {
        match item.kind {
            Kind::Diagnostics { step } => Some(step),
            _ => None,
        }
    }

    #[test]
    fn a_late_subscriber_sees_every_step_once() {
        let hub = Hub::new(1024);
        for s in 0..10 {
            hub.publish(&diag(s));
        }
        let mut sub = hub.subscribe();
        for s in 10..20 {
            hub.publish(&diag(s));
        }
        hub.publish(&status(JobStatus::Succeeded));
        let mut live = sub.live.take().unwrap();
        let mut steps: Vec<u64> = sub.history.iter().filter_map(step_of).collect();
        let mut last = None;
        while let Ok(item) = live.try_recv() {
            steps.extend(step_of(&item));
            last = Some(item);
        }
        assert_eq!(steps, (0..20).collect::<Vec<_>>());
        assert!(last.unwrap().is_terminal());
    }

    #[test]
    fn a_slow_subscriber_lags_and_the_publisher_goes_on() {
        let hub = Hub::new(4);
        let mut live = hub.subscribe().live.unwrap();
        for s in 0..100 {
            hub.publish(&diag(s));
        }
        assert!(matches!(
            live.try_recv(),
            Err(broadcast::error::TryRecvError::Lagged(96))
        ));
        assert_eq!(step_of(&live.try_recv().unwrap()), Some(96));
        assert_eq!(hub.diagnostics().len(), 100);
    }

    #[test]
    fn after_the_terminal_status_nothing_is_live() {
        let hub = Hub::new(4);
        hub.publish(&diag(0));
        hub.publish(&status(JobStatus::Cancelled));
        hub.publish(&diag(1));
        let sub = hub.subscribe();
        assert!(sub.live.is_none());
        assert_eq!(sub.history.len(), 2);
        assert!(sub.history[1].is_terminal());
    }
}
