//! The per-job hub: the latest messages plus a broadcast channel, updated under one lock.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use axum::extract::ws::Utf8Bytes;
use sph_engine::Frame;
use sph_proto::{FrameRecord, StreamMessage};
use tokio::sync::broadcast;

use super::frames::{FrameLog, Newest};

/// What an [`Item`] is, for decimation and for knowing when a stream ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Diagnostics {
        step: u64,
    },
    Status {
        terminal: bool,
    },
    Lagged,
    /// A fluid frame was recorded (sent only to watchers that asked for frames).
    Frame,
    /// The probes sampled at a step, which come after that step's diagnostics.
    Probes {
        step: u64,
    },
}

impl Kind {
    /// Whether a watcher caught up from the recording up to (not including) step `next` has
    /// had this message already. The probes of step `next − 1` come after its diagnostics, so
    /// the recording's reader, which stops right after those, has not sent them.
    pub fn sent_before(&self, next: u64) -> bool {
        match *self {
            Kind::Diagnostics { step } => step < next,
            Kind::Probes { step } => step + 1 < next,
            _ => false,
        }
    }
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
            StreamMessage::Frame(_) => Kind::Frame,
            StreamMessage::Probes(p) => Kind::Probes { step: p.step },
        };
        // Plain data with finite numbers serializes; a NaN would become `null`, not an error.
        let text = serde_json::to_string(message).unwrap_or_else(|_| "{}".into());
        Item {
            kind,
            text: text.into(),
        }
    }

    /// A message read from a recording: its JSON object as recorded, with the stream's `type`
    /// put first (the bytes a live watcher got, when the values were finite).
    pub fn recorded(kind: Kind, json: &[u8]) -> Item {
        let tag = match kind {
            Kind::Diagnostics { .. } => "diagnostics",
            Kind::Status { .. } => "status",
            Kind::Lagged => "lagged",
            Kind::Frame => "frame",
            Kind::Probes { .. } => "probes",
        };
        let json = String::from_utf8_lossy(json);
        // The reader passes on JSON objects only.
        let fields = json.trim_start().strip_prefix('{').unwrap_or("}");
        let text = if fields.trim_start().starts_with('}') {
            format!("{{\"type\":\"{tag}\"}}")
        } else {
            format!("{{\"type\":\"{tag}\",{fields}")
        };
        Item {
            kind,
            text: text.into(),
        }
    }

    pub fn is_terminal(&self) -> bool {
        self.kind == Kind::Status { terminal: true }
    }
}

/// What a watcher starts from: the messages so far, then the live receiver (`None` when the
/// job has already published its terminal status, which is then the last item of `history`).
#[derive(Debug)]
pub struct Subscription {
    pub history: Vec<Item>,
    pub live: Option<broadcast::Receiver<Item>>,
}

/// How a watcher catches up.
#[derive(Debug)]
pub enum Start {
    /// The hub still holds every message: all of them, then live.
    Memory(Subscription),
    /// Early steps have left the tail: the `head` (the statuses before step 0), then the
    /// diagnostics from the recording (`.partial`) until [`Hub::resume`] takes over.
    Recording { head: Vec<Item> },
}

#[derive(Debug, Default)]
struct State {
    /// What was published before the first diagnostics (`queued`, `running`): kept.
    head: Vec<Item>,
    /// The latest messages from the first diagnostics on, at most `tail_len`.
    tail: VecDeque<Item>,
    /// Diagnostics have left the tail.
    evicted: bool,
    finished: bool,
    frames: FrameLog,
}

impl State {
    /// The step of the oldest diagnostics in the tail.
    fn first_step(&self) -> Option<u64> {
        self.tail.iter().find_map(|i| match i.kind {
            Kind::Diagnostics { step } => Some(step),
            _ => None,
        })
    }
}

/// A job's messages: a bounded tail of the latest and the live channel. The earlier steps of a
/// running job are in its recording, which the flusher writes out at least every 2 s.
#[derive(Debug)]
pub struct Hub {
    state: Mutex<State>,
    live: broadcast::Sender<Item>,
    tail_len: usize,
    /// `State::first_step` once steps were evicted (`u64::MAX` before), read without the lock
    /// by catch-up readers to know when to try [`Hub::resume`].
    first_step: AtomicU64,
    finished: AtomicBool,
}

impl Hub {
    /// A hub whose live channel keeps `capacity` messages for each slow watcher, and whose tail
    /// keeps as many.
    pub fn new(capacity: usize) -> Hub {
        Hub::with_tail(capacity, capacity)
    }

    /// A hub whose live channel keeps `capacity` messages for each slow watcher and whose tail
    /// keeps the latest `tail_len` (at least 2) messages.
    pub fn with_tail(capacity: usize, tail_len: usize) -> Hub {
        Hub {
            state: Mutex::default(),
            live: broadcast::channel(capacity.max(1)).0,
            tail_len: tail_len.max(2),
            first_step: AtomicU64::new(u64::MAX),
            finished: AtomicBool::new(false),
        }
    }

    /// Appends `message` to the tail and sends it to the watchers; never blocks on them.
    /// Nothing is published after a terminal status.
    pub fn publish(&self, message: &StreamMessage) {
        let item = Item::new(message);
        let mut state = self.lock();
        if state.finished {
            return;
        }
        self.append(&mut state, item);
    }

    /// Keeps `frame` as the newest fluid frame, then publishes its `frame` message: a watcher
    /// who hears of it can fetch it at once.
    pub fn publish_frame(&self, frame: Frame<'static>) {
        let frame = std::sync::Arc::new(frame);
        let mut state = self.lock();
        if state.finished {
            return;
        }
        let record = state.frames.push(frame);
        self.append(&mut state, Item::new(&StreamMessage::Frame(record)));
    }

    /// The fluid frames the recording held before this run's first (a continued recording).
    pub fn preload_frames(&self, records: Vec<FrameRecord>) {
        self.lock().frames.preload(records);
    }

    /// Every fluid frame recorded so far.
    pub fn frame_records(&self) -> Vec<FrameRecord> {
        self.lock().frames.records()
    }

    /// How many fluid frames were recorded so far, and the newest one this run recorded.
    pub fn newest_frame(&self) -> (u64, Option<Newest>) {
        let state = self.lock();
        (state.frames.len(), state.frames.newest())
    }

    /// Appends `item` to the tail (or the head) and sends it to the watchers.
    fn append(&self, state: &mut State, item: Item) {
        state.finished = item.is_terminal();
        let before_steps = state.tail.is_empty() && !state.evicted;
        if before_steps && !matches!(item.kind, Kind::Diagnostics { .. }) {
            state.head.push(item.clone());
        } else {
            state.tail.push_back(item.clone());
            if state.tail.len() > self.tail_len {
                state.tail.pop_front();
                state.evicted = true;
                let first = state.first_step().unwrap_or(u64::MAX);
                self.first_step.store(first, Ordering::Release);
            }
        }
        if state.finished {
            self.finished.store(true, Ordering::Release);
        }
        // An error only means that nobody is watching right now.
        let _ = self.live.send(item);
    }

    /// Where a new watcher starts: everything from memory while the hub still has it all,
    /// else from the recording.
    pub fn subscribe(&self) -> Start {
        let state = self.lock();
        if state.evicted {
            return Start::Recording {
                head: state.head.clone(),
            };
        }
        Start::Memory(Subscription {
            history: state.head.iter().chain(&state.tail).cloned().collect(),
            live: (!state.finished).then(|| self.live.subscribe()),
        })
    }

    /// Whether the tail now reaches back to step `next` (a reader that has every step before
    /// `next` from the recording can [`Hub::resume`]); a hint, taken without the lock.
    pub fn reaches(&self, next: u64) -> bool {
        self.first_step.load(Ordering::Acquire) <= next
    }

    /// Whether the terminal status has been published (the recording is then complete).
    pub fn is_finished(&self) -> bool {
        self.finished.load(Ordering::Acquire)
    }

    /// For a watcher that has every step before `next`: the tail's messages from step `next`
    /// on and the live receiver, or `None` when the tail no longer reaches back that far (read
    /// more of the recording first).
    pub fn try_resume(&self, next: u64) -> Option<Subscription> {
        match self.resume(next) {
            (0, subscription) => Some(subscription),
            _ => None,
        }
    }

    /// [`Hub::try_resume`], whatever the tail holds: the first number counts the steps from
    /// `next` that the tail no longer has (the recording ended short of them).
    pub fn resume(&self, next: u64) -> (u64, Subscription) {
        let state = self.lock();
        let skipped = state
            .first_step()
            .map_or(0, |first| first.saturating_sub(next));
        let history = state
            .tail
            .iter()
            .filter(|i| !i.kind.sent_before(next))
            .cloned()
            .collect();
        let live = (!state.finished).then(|| self.live.subscribe());
        (skipped, Subscription { history, live })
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
        let Start::Memory(mut sub) = hub.subscribe() else {
            panic!("the hub holds every step");
        };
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
        let Start::Memory(sub) = hub.subscribe() else {
            panic!("nothing was published yet");
        };
        let mut live = sub.live.unwrap();
        for s in 0..100 {
            hub.publish(&diag(s));
        }
        assert!(matches!(
            live.try_recv(),
            Err(broadcast::error::TryRecvError::Lagged(96))
        ));
        assert_eq!(step_of(&live.try_recv().unwrap()), Some(96));
        assert!(hub.lock().tail.len() <= 4, "the tail is bounded");
    }

    #[test]
    fn after_the_terminal_status_nothing_is_live() {
        let hub = Hub::new(4);
        hub.publish(&diag(0));
        hub.publish(&status(JobStatus::Cancelled));
        hub.publish(&diag(1));
        let Start::Memory(sub) = hub.subscribe() else {
            panic!("two messages fit");
        };
        assert!(sub.live.is_none());
        assert_eq!(sub.history.len(), 2);
        assert!(sub.history[1].is_terminal());
    }

    #[test]
    fn the_tail_is_bounded_and_a_late_watcher_resumes_where_the_recording_stops() {
        let hub = Hub::with_tail(64, 8);
        hub.publish(&status(JobStatus::Queued));
        hub.publish(&status(JobStatus::Running));
        for s in 0..8 {
            hub.publish(&diag(s));
        }
        assert!(matches!(hub.subscribe(), Start::Memory(_)));
        assert!(!hub.reaches(0), "nothing left the tail yet");
        for s in 8..100 {
            hub.publish(&diag(s));
        }
        assert_eq!(hub.lock().tail.len(), 8);
        let Start::Recording { head } = hub.subscribe() else {
            panic!("steps 0 to 91 have left the tail");
        };
        assert_eq!(head.len(), 2, "queued and running are kept");
        assert!(!hub.reaches(91) && hub.reaches(92) && hub.reaches(99));
        assert!(hub.try_resume(91).is_none());
        let sub = hub.try_resume(95).unwrap();
        let steps: Vec<u64> = sub.history.iter().filter_map(step_of).collect();
        assert_eq!(steps, (95..100).collect::<Vec<_>>());
        let (skipped, sub) = hub.resume(80);
        assert_eq!(skipped, 12, "steps 80 to 91 are in neither");
        assert_eq!(sub.history.len(), 8);
        hub.publish(&status(JobStatus::Succeeded));
        assert!(hub.is_finished());
        let sub = hub.try_resume(100).unwrap();
        assert!(sub.live.is_none());
        assert_eq!(sub.history.len(), 1);
        assert!(sub.history[0].is_terminal());
    }

    fn frame(step: u64, particles: usize) -> Frame<'static> {
        Frame {
            step,
            t: step as f64 * 0.1,
            x: vec![[0.0; 3]; particles].into(),
            v: vec![[0.0; 3]; particles].into(),
            rho: vec![1.0; particles].into(),
            p: vec![1.0; particles].into(),
            u: vec![1.0; particles].into(),
            h: vec![0.1; particles].into(),
            m: vec![0.1; particles].into(),
        }
    }

    #[test]
    fn a_frame_message_names_the_newest_frame_kept_and_counts_after_a_preload() {
        let hub = Hub::new(64);
        let earlier = |index| FrameRecord {
            index,
            step: index * 10,
            t: index as f64,
            particles: 3,
        };
        hub.preload_frames(vec![earlier(0), earlier(1)]);
        assert!(hub.newest_frame().1.is_none(), "no frame of this run yet");
        let Start::Memory(sub) = hub.subscribe() else {
            panic!("nothing was published yet");
        };
        let mut live = sub.live.unwrap();
        hub.publish(&diag(20));
        hub.publish_frame(frame(20, 3));
        assert_eq!(
            live.try_recv().unwrap().kind,
            Kind::Diagnostics { step: 20 }
        );
        let item = live.try_recv().unwrap();
        assert_eq!(item.kind, Kind::Frame);
        let StreamMessage::Frame(record) = serde_json::from_str(item.text.as_str()).unwrap() else {
            panic!("not a frame message: {}", item.text.as_str());
        };
        assert_eq!((record.index, record.step, record.particles), (2, 20, 3));
        let (count, newest) = hub.newest_frame();
        let newest = newest.unwrap();
        assert_eq!((count, newest.record, newest.frame.step), (3, record, 20));
        hub.publish_frame(frame(30, 3));
        assert_eq!(hub.newest_frame().1.unwrap().record.index, 3);
        let steps: Vec<u64> = hub.frame_records().iter().map(|r| r.step).collect();
        assert_eq!(steps, [0, 10, 20, 30]);
        // After the terminal status, nothing more is kept.
        hub.publish(&status(JobStatus::Succeeded));
        hub.publish_frame(frame(40, 3));
        assert_eq!(hub.newest_frame().0, 4);
    }

    #[test]
    fn a_recorded_message_is_the_live_text_and_passes_nulls_through() {
        let StreamMessage::Diagnostics(d) = diag(7) else {
            unreachable!()
        };
        let json = serde_json::to_vec(&d).unwrap();
        let item = Item::recorded(Kind::Diagnostics { step: 7 }, &json);
        assert_eq!(item.text, Item::new(&diag(7)).text);
        let nulls = br#"{"step":3,"t":0.3,"kinetic_energy":null}"#;
        let item = Item::recorded(Kind::Diagnostics { step: 3 }, nulls);
        assert_eq!(
            item.text.as_str(),
            r#"{"type":"diagnostics","step":3,"t":0.3,"kinetic_energy":null}"#
        );
        let empty = Item::recorded(Kind::Status { terminal: false }, b" {} ");
        assert_eq!(empty.text.as_str(), r#"{"type":"status"}"#);
    }
}
