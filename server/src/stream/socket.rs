//! Sending a job's messages over a WebSocket: live (history, then the broadcast channel) or
//! recorded (paced by simulation time). Both end with the terminal status, then a normal close.

use std::time::Duration;

use axum::extract::ws::{close_code, CloseFrame, Message, WebSocket};
use futures_util::stream::{SplitSink, SplitStream};
use futures_util::{SinkExt, StreamExt};
use sph_proto::StreamMessage;
use tokio::sync::broadcast::error::RecvError;
use tokio::time::Instant;

use super::{Decimator, Item, Subscription};

/// A watcher that does not take a message within this time is dropped.
const SEND_TIMEOUT: Duration = Duration::from_secs(30);
/// How long to wait for the watcher to answer our close frame.
const CLOSE_TIMEOUT: Duration = Duration::from_secs(5);
/// Longest pause of a replay between two messages.
const MAX_PAUSE: Duration = Duration::from_secs(3600);

/// A recorded message with its simulation time.
#[derive(Debug, Clone)]
pub struct Timed {
    pub t: f64,
    pub item: Item,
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
    fn new(socket: WebSocket, every: u64) -> Outlet {
        let (sink, inbox) = socket.split();
        Outlet {
            sink,
            inbox,
            decimator: Decimator::new(every),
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
    async fn close(mut self) {
        let frame = CloseFrame {
            code: close_code::NORMAL,
            reason: "".into(),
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

/// Streams a live job: its history, then live messages; `lagged` when the watcher fell behind.
pub async fn send_live(socket: WebSocket, subscription: Subscription, every: u64) {
    let mut out = Outlet::new(socket, every);
    for item in subscription.history {
        if out.push(item).await.is_err() {
            return;
        }
    }
    if let Some(mut live) = subscription.live {
        while !out.ended {
            let next = tokio::select! {
                next = live.recv() => next,
                () = closed(&mut out.inbox) => return,
            };
            let item = match next {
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

/// Streams recorded messages, paced by simulation time divided by `speed` (0: no pauses).
pub async fn send_recorded(socket: WebSocket, messages: Vec<Timed>, speed: f64, every: u64) {
    let mut out = Outlet::new(socket, every);
    let start = Instant::now();
    let t0 = messages.first().map_or(0.0, |m| m.t);
    for Timed { t, item } in messages {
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
        if out.push(item).await.is_err() {
            return;
        }
    }
    out.close().await;
}
