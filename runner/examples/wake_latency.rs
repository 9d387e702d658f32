//! How late the second half of a `rayon::join` starts after the pool sat idle, with and without
//! a [`WarmPool`](sph_runner::WarmPool): the measurement behind `runner/src/warm_pool.rs`.
//!
//! `cargo run --release -p sph-runner --example wake_latency` (add `-- warm` for the pollers).

use std::time::{Duration, Instant};

fn spin(d: Duration) {
    let t = Instant::now();
    while t.elapsed() < d {
        std::hint::spin_loop();
    }
}

fn main() {
    let warm = std::env::args().nth(1).as_deref() == Some("warm");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a pool of two threads");
    pool.install(|| {
        let _warm = warm.then(sph_runner::WarmPool::start);
        println!("pollers: {}", if warm { "on" } else { "off" });
        for task_us in [30u64, 100, 1000] {
            for gap_us in [0u64, 20, 1000] {
                let reps = 100;
                let (mut total, mut late) = (Duration::ZERO, Duration::ZERO);
                for _ in 0..reps {
                    spin(Duration::from_micros(gap_us)); // serial work: the other thread idles
                    let t = Instant::now();
                    let task = Duration::from_micros(task_us);
                    let (_, started) = rayon::join(
                        || spin(task),
                        || {
                            let started = t.elapsed();
                            spin(task);
                            started
                        },
                    );
                    total += t.elapsed();
                    late += started;
                }
                println!(
                    "halves of {task_us:4} µs after {gap_us:4} µs idle: join {:8.1?}, second half \
                     started {:7.1?} late",
                    total / reps,
                    late / reps
                );
            }
        }
    });
}
