//! `Lease`: a node's hold on one job. It is renewed by a compare-and-set of the job's
//! [`Owner`] entry (and an in-progress acknowledgement of its queue message) every quarter
//! lease. Writes are allowed only while the last renewal started less than 80 % of a lease
//! ago: a node frozen past its lease (SIGSTOP) finds its lease stale when it wakes, before any
//! write, and its next renewal fails on the revision another node's claim changed, which
//! fences it for good.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use async_nats::jetstream::kv;

use super::Owner;

#[derive(Debug)]
pub struct Lease {
    owners: kv::Store,
    id: String,
    node: String,
    pub epoch: u64,
    revision: AtomicU64,
    /// When the last successful renewal was sent.
    renewed: Mutex<Instant>,
    duration: Duration,
    fenced: AtomicBool,
    /// The claim is over (completed or handed back): renewals stop.
    ended: AtomicBool,
    /// One compare-and-set at a time: two with the same revision would fence each other.
    writing: tokio::sync::Mutex<()>,
}

/// Why a renewal failed.
#[derive(Debug, PartialEq, Eq)]
pub enum Renewal {
    /// Another claim changed the entry: this node no longer holds the job.
    Fenced,
    /// NATS did not answer; the lease may still be held.
    Unreachable,
}

impl Lease {
    pub fn new(
        owners: kv::Store,
        id: &str,
        node: &str,
        epoch: u64,
        revision: u64,
        duration: Duration,
    ) -> Lease {
        Lease {
            owners,
            id: id.to_string(),
            node: node.to_string(),
            epoch,
            revision: AtomicU64::new(revision),
            renewed: Mutex::new(Instant::now()),
            duration,
            fenced: AtomicBool::new(false),
            ended: AtomicBool::new(false),
            writing: tokio::sync::Mutex::new(()),
        }
    }

    /// Whether this node may write for the job now.
    pub fn valid(&self) -> bool {
        !self.is_fenced() && self.since_renewal() < self.duration.mul_f64(0.8)
    }

    pub fn is_fenced(&self) -> bool {
        self.fenced.load(Ordering::Relaxed)
    }

    pub fn fence(&self) {
        self.fenced.store(true, Ordering::Relaxed);
    }

    pub fn end(&self) {
        self.ended.store(true, Ordering::Relaxed);
    }

    pub fn is_ended(&self) -> bool {
        self.ended.load(Ordering::Relaxed)
    }

    fn since_renewal(&self) -> Duration {
        self.renewed
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .elapsed()
    }

    /// The interval between renewals.
    pub fn period(&self) -> Duration {
        self.duration / 4
    }

    /// Compare-and-sets the owner entry to `owner` (this node's, at this epoch).
    pub async fn write(&self, owner: &Owner) -> Result<(), Renewal> {
        if self.is_fenced() {
            return Err(Renewal::Fenced);
        }
        let _one = self.writing.lock().await;
        let sent = Instant::now();
        let revision = self.revision.load(Ordering::Relaxed);
        match self
            .owners
            .update(&self.id, owner.to_bytes(), revision)
            .await
        {
            Ok(next) => {
                self.revision.store(next, Ordering::Relaxed);
                *self.renewed.lock().unwrap_or_else(|p| p.into_inner()) = sent;
                Ok(())
            }
            Err(e) if e.kind() == kv::UpdateErrorKind::WrongLastRevision => {
                tracing::warn!(job = self.id, epoch = self.epoch, "claim lost: fenced");
                self.fence();
                Err(Renewal::Fenced)
            }
            Err(e) => {
                tracing::warn!(job = self.id, error = %e, "claim not renewed");
                Err(Renewal::Unreachable)
            }
        }
    }

    /// Renews the claim as it stands.
    pub async fn renew(&self) -> Result<(), Renewal> {
        self.write(&self.held()).await
    }

    /// The owner entry of this claim while it runs.
    pub fn held(&self) -> Owner {
        Owner {
            node: Some(self.node.clone()),
            epoch: self.epoch,
            done: None,
        }
    }
}
