//! Keeps the threads of a rayon pool awake while one job steps.
//!
//! A rayon thread that finds no work sleeps after a few tens of microseconds, and waking it
//! takes 25–80 µs on the VMs we run on (measured: a `join` of two 100 µs halves after a 1 ms
//! serial gap took 240 µs, its second half starting 78 µs late). A step of a small case runs a
//! dozen parallel passes of tens to hundreds of microseconds with serial work between them, so
//! each pass paid that latency, which is why two threads barely beat one below ~1e4 particles.
//! OpenMP codes (PySPH among them) spin at their barriers for the same reason.
//!
//! While a [`WarmPool`] lives, every other thread of the current pool runs a poller that takes
//! the pool's pending work as soon as it appears (`rayon::yield_now`), and between polls spins,
//! or gives its core to the OS scheduler once it has been idle for a while, so that a machine
//! shared with other processes loses little. Use it only on a pool that runs one job at a time:
//! a poller could otherwise start on a thread that is waiting inside another job's pass and hold
//! that job up until this one ends. Results do not change: only who runs which task, and when.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Idle time after which a poller yields its core to the OS between polls.
const SPIN_BEFORE_YIELD: Duration = Duration::from_micros(200);

/// The guard: the pollers stop when it is dropped.
#[derive(Debug)]
#[must_use = "the pool stays warm only while the guard lives"]
pub struct WarmPool {
    done: Arc<AtomicBool>,
}

impl WarmPool {
    /// Starts a poller on every other thread of the current rayon pool (none with one thread,
    /// or outside a pool).
    pub fn start() -> Self {
        let done = Arc::new(AtomicBool::new(false));
        if let (Some(me), true) = (
            rayon::current_thread_index(),
            rayon::current_num_threads() > 1,
        ) {
            let stop = Arc::clone(&done);
            rayon::spawn_broadcast(move |ctx| {
                if ctx.index() != me {
                    poll_until(&stop);
                }
            });
        }
        WarmPool { done }
    }
}

impl Drop for WarmPool {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Release);
    }
}

fn poll_until(stop: &AtomicBool) {
    let mut idle_since = Instant::now();
    while !stop.load(Ordering::Acquire) {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => idle_since = Instant::now(),
            Some(rayon::Yield::Idle) if idle_since.elapsed() > SPIN_BEFORE_YIELD => {
                std::thread::yield_now()
            }
            Some(rayon::Yield::Idle) => std::hint::spin_loop(),
            None => return,
        }
    }
}
