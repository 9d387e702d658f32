//! Sending a job's messages over a WebSocket: live (what the hub holds or the recording has,
//! then the broadcast channel) or recorded (paced by simulation time). Both end with the
//! terminal status, then a normal close; a recording that stops being readable ends with the
//! job's terminal status and a close with code 1011 and the reason.

use std::time::Duration;

use axum::extract::ws::{close_code, CloseFrame, Message, WebSocket};
use futures_util::stream::{SplitSink, SplitStream};
use futures_util::{SinkExt, StreamExt};
use sph_proto::StreamMessage;
use tokio::sync::broadcast::error::RecvError;
use tokio::sync::mpsc;
use tokio::time::Instant;

use super::reader::{Event, Timed};
use super::{Decimator, Item, Subscription};

/// A watcher that does not take a message within this time is dropped.
const SEND_TIMEOUT: Duration = Duration::from_secs(30);
/// How long to wait for the watcher to answer our close frame.
const CLOSE_TIMEOUT: Duration = Duration::from_secs(5);
/// Longest pause of a replay between two messages.
const MAX_PAUSE: Duration = Duration::from_secs(3600);

/// The longest close reason a close frame carries (125 bytes of payload less the code).
const MAX_CLOSE_REASON: usize = 123;

/// Where a live watcher starts.
#[derive(Debug)]
pub enum Live {
    /// Everything from the hub.
    Memory(Subscription),
    /// The statuses before step 0, then the recording's steps from a catch-up reader, which
    /// ends by handing over to the hub.
    Recording {
        head: Vec<Item>,
        events: mpsc::Receiver<Event>,
    },
}

/// The watcher went away (closed, errored or stopped reading).
struct Gone;

/// The sending half, decimating, and the receiving half, read only to notice a close.
struct Outlet {
    sink: SplitSink<WebSocket, Message>,
    inbox: SplitStream<WebSocket>,
    decimator: Decimator,
    /// The terminal status has been sent.
    ended: bool,
}

impl Outlet {
    fn new(socket: WebSocket, decimator: Decimator) -> Outlet {
        let (sink, inbox) = socket.split();
        Outlet {
            sink,
            inbox,
            decimator,
            ended: false,
        }
    }

    /// Sends what `item` releases after decimation.
    async fn push(&mut self, item: Item) -> Result<(), Gone> {
        let mut out = Vec::with_capacity(2);
        self.decimator.push(item, &mut out);
        for item in out {
            let terminal = item.is_terminal();
            match tokio::time::timeout(SEND_TIMEOUT, self.sink.send(Message::Text(item.text))).await
            {
                Ok(Ok(())) => {}
                _ => return Err(Gone),
            }
            self.ended |= terminal;
        }
        Ok(())
    }

    /// A normal close frame, then a short wait for the watcher's answer.
    async fn close(self) {
        self.close_with(close_code::NORMAL, "").await;
    }

    /// A close frame with `code` and `reason` (cut to what a frame holds).
    async fn close_with(mut self, code: u16, reason: &str) {
        let mut end = reason.len().min(MAX_CLOSE_REASON);
        while !reason.is_char_boundary(end) {
            end -= 1;
        }
        let frame = CloseFrame {
            code,
            reason: reason[..end].into(),
        };
        if self.sink.send(Message::Close(Some(frame))).await.is_ok() {
            let _ = tokio::time::timeout(CLOSE_TIMEOUT, closed(&mut self.inbox)).await;
        }
    }
}

/// Resolves when the watcher closes or the connection drops (cancel-safe).
async fn closed(inbox: &mut SplitStream<WebSocket>) {
    loop {
        match inbox.next().await {
            Some(Ok(Message::Close(_))) | Some(Err(_)) | None => return,
            Some(Ok(_)) => {}
        }
    }
}

/// Streams a live job: its messages so far (from the hub, or the recording and then the hub),
/// then live messages; `lagged` when the watcher fell behind. `decimator` picks the steps
/// (`from_step`, `every`).
pub async fn send_live(socket: WebSocket, start: Live, decimator: Decimator) {
    let mut out = Outlet::new(socket, decimator);
    let (subscription, next) = match start {
        Live::Memory(subscription) => (subscription, 0),
        Live::Recording { head, mut events } => {
            for item in head {
                if out.push(item).await.is_err() {
                    return;
                }
            }
            loop {
                let event = tokio::select! {
                    event = events.recv() => event,
                    () = closed(&mut out.inbox) => return,
                };
                match event {
                    Some(Event::Item(timed)) => {
                        if out.push(timed.item).await.is_err() {
                            return;
                        }
                    }
                    Some(Event::Resume {
                        next,
                        skipped,
                        subscription,
                    }) => {
                        if skipped > 0 {
                            let lagged = Item::new(&StreamMessage::Lagged { skipped });
                            if out.push(lagged).await.is_err() {
                                return;
                            }
                        }
                        break (subscription, next);
                    }
                    Some(Event::Unreadable(_) | Event::End) => {}
                    None => {
                        out.close_with(close_code::ERROR, "catching up from the recording failed")
                            .await;
                        return;
                    }
                }
            }
        }
    };
    for item in subscription.history {
        if out.push(item).await.is_err() {
            return;
        }
    }
    if let Some(mut live) = subscription.live {
        while !out.ended {
            let next_item = tokio::select! {
                next = live.recv() => next,
                () = closed(&mut out.inbox) => return,
            };
            let item = match next_item {
                // Already sent from the recording, which is written before the hub is fed.
                Ok(item) if item.kind.sent_before(next) => continue,
                Ok(item) => item,
                Err(RecvError::Lagged(skipped)) => Item::new(&StreamMessage::Lagged { skipped }),
                Err(RecvError::Closed) => break,
            };
            if out.push(item).await.is_err() {
                return;
            }
        }
    }
    out.close().await;
}

/// Streams a recording's messages from a reader (`first` already taken from it), paced by simulation time divided by `speed`
/// (0: no pauses), the steps `decimator` picks. A recording that does not end with a terminal status (unreadable from some
/// point, or cut short) is followed by `last`, the job's terminal status; an unreadable one
/// is then closed with code 1011 and the reason.
pub async fn send_recorded(
    socket: WebSocket,
    mut first: Option<Event>,
    mut events: mpsc::Receiver<Event>,
    speed: f64,
    decimator: Decimator,
    last: Timed,
) {
    let mut out = Outlet::new(socket, decimator);
    let start = Instant::now();
    let mut t0 = None;
    let mut unreadable = None;
    let mut ended = false;
    loop {
        let event = match first.take() {
            Some(event) => event,
            None => match events.recv().await {
                Some(event) => event,
                None => break,
            },
        };
        let Timed { t, item } = match event {
            Event::Item(timed) => timed,
            Event::Unreadable(reason) => {
                unreadable = Some(reason);
                break;
            }
            Event::End | Event::Resume { .. } => break,
        };
        let t0 = *t0.get_or_insert(t);
        if speed > 0.0 {
            let pause = Duration::try_from_secs_f64(((t - t0) / speed).max(0.0))
                .unwrap_or(MAX_PAUSE)
                .min(MAX_PAUSE);
            let due = start + pause;
            if due > Instant::now() {
                tokio::select! {
                    () = tokio::time::sleep_until(due) => {}
                    () = closed(&mut out.inbox) => return,
                }
            }
        }
        ended = item.is_terminal();
        if out.push(item).await.is_err() {
            return;
        }
    }
    if !ended && out.push(last.item).await.is_err() {
        return;
    }
    match unreadable {
        Some(reason) => {
            let reason = format!("recording unreadable: {reason}");
            out.close_with(close_code::ERROR, &reason).await;
        }
        None => out.close().await,
    }
}

/// Streams events followed from elsewhere (a cluster's JetStream) until the terminal status,
/// then a normal close; events that stop before it close with code 1011.
pub async fn send_followed(
    socket: WebSocket,
    mut events: mpsc::Receiver<Event>,
    decimator: Decimator,
) {
    let mut out = Outlet::new(socket, decimator);
    while !out.ended {
        let event = tokio::select! {
            event = events.recv() => event,
            () = closed(&mut out.inbox) => return,
        };
        match event {
            Some(Event::Item(timed)) => {
                if out.push(timed.item).await.is_err() {
                    return;
                }
            }
            Some(Event::End) => break,
            Some(Event::Unreadable(_) | Event::Resume { .. }) => {}
            None => {
                out.close_with(
                    close_code::ERROR,
                    "the cluster's stream of this job stopped",
                )
                .await;
                return;
            }
        }
    }
    out.close().await;
}
