//! How long a cache line takes to go from one core to another and back: two threads take turns
//! to advance one atomic counter, each waiting for the other's value. On a VM whose vCPUs sit
//! on different dies of the host this is several times a bare machine's (docs/performance.md,
//! "The pair loop in SIMD lanes": what the passes around the forces pay on two threads).
//!
//! `cargo run --release -p sph-runner --example line_round_trip` (the count of round trips as
//! an argument; 200,000 by default).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

fn main() {
    let trips: u64 = std::env::args()
        .nth(1)
        .map_or(200_000, |s| s.parse().expect("a count of round trips"));
    let turn = AtomicU64::new(0);
    // Waits until `turn` holds `expect`, then passes it on.
    let play = |first: u64| {
        for i in 0..trips {
            let expect = 2 * i + first;
            while turn.load(Ordering::Acquire) != expect {
                std::hint::spin_loop();
            }
            turn.store(expect + 1, Ordering::Release);
        }
    };
    let started = Instant::now();
    std::thread::scope(|s| {
        s.spawn(|| play(1));
        play(0);
    });
    let per_trip = started.elapsed().as_secs_f64() / trips as f64;
    println!("{trips} round trips, {:.1} ns each", per_trip * 1e9);
}
