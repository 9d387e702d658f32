//! A watcher of a cluster's job, on any node: the job's events read from JetStream by an
//! ordered consumer (history first, then live, one message at a time: O(1) memory), handed to
//! the socket as the [`Event`]s a recording's reader would send. The stream protocol is the
//! standalone server's.

use std::sync::Arc;

use async_nats::jetstream::consumer;
use futures_util::StreamExt;
use sph_proto::StreamMessage;
use tokio::sync::mpsc;

use super::{names, Cluster};
use crate::stream::{Event, Item, Timed};

/// Events buffered between the consumer and the socket.
const BUFFER: usize = 64;

impl Cluster {
    /// The job's events from its first; the channel ends after the terminal status, or closes
    /// without it when the cluster's stream fails.
    pub async fn events(self: &Arc<Self>, id: &str) -> anyhow::Result<mpsc::Receiver<Event>> {
        let consumer = self
            .events
            .create_consumer(consumer::pull::OrderedConfig {
                filter_subject: names::all_events(id),
                deliver_policy: consumer::DeliverPolicy::All,
                ..Default::default()
            })
            .await
            .map_err(|e| anyhow::anyhow!("following the job's events: {e}"))?;
        let mut messages = consumer
            .messages()
            .await
            .map_err(|e| anyhow::anyhow!("following the job's events: {e}"))?;
        let (tx, rx) = mpsc::channel(BUFFER);
        tokio::spawn(async move {
            while let Some(next) = messages.next().await {
                let message = match next {
                    Ok(message) => message,
                    Err(e) => {
                        tracing::warn!(error = %e, "the job's events stopped");
                        return;
                    }
                };
                for parsed in super::messages(&message.payload) {
                    let t = match &parsed {
                        StreamMessage::Diagnostics(d) => d.t,
                        StreamMessage::Status(s) => s.t,
                        StreamMessage::Probes(p) => p.t,
                        _ => 0.0,
                    };
                    let item = Item::new(&parsed);
                    let terminal = item.is_terminal();
                    if tx.send(Event::Item(Timed { t, item })).await.is_err() {
                        return;
                    }
                    if terminal {
                        let _ = tx.send(Event::End).await;
                        return;
                    }
                }
            }
        });
        Ok(rx)
    }
}
