//! Cancellation takes effect within a second at any point of a job (issue #12): in the set-up,
//! inside a step, in frame output and recording. A job of 0.6 million particles, whose set-up
//! and steps each take longer than that here, is cancelled by a flag flipped from another thread;
//! the time from the flip to `run_job`'s return is measured, the job's own work excluded.
//!
//! And a frame interval far below the rounding step of t (1e-300) no longer holds a job at one
//! step for good: it steps, and it can be cancelled.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, JobStatus, Limits};
use sph_runner::{run_job, JobSpec, Observer, ObserverError};

/// A uniform gas at rest, periodic on every axis, 96 × 96 × 64 = 589,824 particles; the
/// default numerics (summation density with adaptive h, viscosity and conductivity).
fn big_case(frame_interval: f64) -> String {
    let s = 1.0 / 96.0;
    serde_json::json!({
        "name": "cancel_3d",
        "dimension": 3,
        "domain": { "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 64.0 * s],
                    "boundaries": ["periodic", "periodic", "periodic"] },
        "particles": [{ "box": { "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 64.0 * s] },
                        "spacing": s, "density": 1.0, "pressure": 1.0 }],
        "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } } },
        "time": { "end": 1.0 },
        "output": { "frame_interval": frame_interval }
    })
    .to_string()
}

/// Tells the test thread what the run reached, and answers the flag.
struct Watch {
    cancel: Arc<AtomicBool>,
    steps: mpsc::Sender<(u64, Instant)>,
    frames: Arc<AtomicU64>,
}

impl Observer for Watch {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        let _ = self.steps.send((d.step, Instant::now()));
        Ok(())
    }
    fn on_frame(&mut self, _f: &Frame) -> Result<(), ObserverError> {
        self.frames.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// When to flip the flag.
#[derive(Debug, Clone, Copy)]
enum Moment {
    /// `delay` after the job started, before its step 0 (the set-up).
    SetUp { delay: Duration },
    /// After the diagnostics of `step` arrived, by `fraction` of the time since the previous
    /// step's: half way through the next step when steps take about as long.
    AfterStep { step: u64, fraction: f64 },
}

/// Runs the big case, flips the flag at `moment` and returns (the job's status, the steps
/// reached when the flag flipped, the time from the flip to `run_job`'s return, the longest
/// time between two steps' diagnostics).
fn cancel_at(case_json: &str, moment: Moment) -> (JobStatus, Option<u64>, Duration, Duration) {
    let limits = Limits::default();
    let case = sph_proto::parse_case(case_json, &limits).expect("valid case");
    let dir = tempfile::tempdir().unwrap();
    let recording = dir.path().join("cancel.mcap");
    let cancel = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel();
    let mut watch = Watch {
        cancel: Arc::clone(&cancel),
        steps: tx,
        frames: Arc::new(AtomicU64::new(0)),
    };
    let started = Instant::now();
    std::thread::scope(|scope| {
        let flipper = scope.spawn(move || {
            let mut seen: Option<u64> = None;
            let mut times = Vec::new();
            let flip_at = match moment {
                Moment::SetUp { delay } => started + delay,
                Moment::AfterStep { step, fraction } => loop {
                    let (s, at) = rx
                        .recv_timeout(Duration::from_secs(600))
                        .expect("the job reaches the step");
                    let previous = times.last().copied().unwrap_or(at);
                    times.push(at);
                    seen = Some(s);
                    if s == step {
                        break at + (at - previous).mul_f64(fraction);
                    }
                },
            };
            // Steps that arrive before the flip still count as reached.
            while let Ok((s, at)) =
                rx.recv_timeout(flip_at.saturating_duration_since(Instant::now()))
            {
                times.push(at);
                seen = Some(s);
            }
            cancel.store(true, Ordering::Relaxed);
            let flipped = Instant::now();
            // Drain whatever the job still reports, to measure its step times.
            while let Ok((_, at)) = rx.recv() {
                times.push(at);
            }
            (flipped, seen, times)
        });
        let outcome = run_job(
            JobSpec {
                case: &case,
                case_json,
                recording: Some(&recording),
                stop_after_steps: None,
                start: sph_runner::Start::Fresh,
                checkpoints: None,
            },
            &mut watch,
        );
        let returned = Instant::now();
        drop(watch); // closes the channel
        let (flipped, seen, times) = flipper.join().unwrap();
        let longest_step = times
            .windows(2)
            .map(|w| w[1] - w[0])
            .max()
            .unwrap_or_default();
        assert!(
            outcome.recording.is_some(),
            "a cancelled job keeps its recording"
        );
        (
            outcome.status.status,
            seen,
            returned.saturating_duration_since(flipped),
            longest_step,
        )
    })
}

const BOUND: Duration = Duration::from_secs(1);

#[test]
fn cancel_takes_effect_within_a_second_anywhere() {
    // In the set-up: the lattice, the first densities and forces of a million particles.
    let (status, seen, latency, _) = cancel_at(
        &big_case(0.5),
        Moment::SetUp {
            delay: Duration::from_millis(400),
        },
    );
    println!("set-up: cancelled {latency:?} after the flip");
    assert_eq!(seen, None, "the flag flipped during the set-up");
    assert_eq!(status, JobStatus::Cancelled);
    assert!(latency < BOUND, "set-up: {latency:?}");

    // Inside a step (frames only at 0 and the end).
    let (status, seen, latency, step) = cancel_at(
        &big_case(0.5),
        Moment::AfterStep {
            step: 1,
            fraction: 0.5,
        },
    );
    println!("step: cancelled {latency:?} after the flip; a step takes {step:?}");
    assert_eq!(status, JobStatus::Cancelled);
    assert_eq!(seen, Some(1), "the flag flipped inside step 2");
    assert!(latency < BOUND, "inside a step: {latency:?}");

    // In frame output and recording: a frame is due after every step (dt ≈ 3e-3), so the flip
    // right after
    // step 1's diagnostics lands in the frame's density pass or in its recording.
    let (status, _, latency, _) = cancel_at(
        &big_case(1e-4),
        Moment::AfterStep {
            step: 1,
            fraction: 0.0,
        },
    );
    println!("frame output: cancelled {latency:?} after the flip");
    assert_eq!(status, JobStatus::Cancelled);
    assert!(latency < BOUND, "frame output: {latency:?}");
}

/// `sod_1d` with `frame_interval` 1e-300 set after validation (which now refuses it: more
/// frames than `Limits::max_frames`): the job used to stay at step 1 for good, not even
/// cancellable.
fn tiny_interval_case() -> (sph_proto::Case, String) {
    let mut json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/sod_1d.json"))
            .unwrap(),
    )
    .unwrap();
    json["time"]["max_steps"] = serde_json::json!(40);
    let text = json.to_string();
    let mut case = sph_proto::parse_case(&text, &Limits::default()).unwrap();
    case.output.frame_interval = 1e-300;
    (case, text)
}

/// Runs `run_job` on another thread, with the flag flipped once `cancel_after` steps are
/// reported; fails the test instead of hanging when the job does not end. Returns the status
/// and the number of frames.
fn job_within(
    case: sph_proto::Case,
    json: String,
    cancel_after: Option<u64>,
    limit: Duration,
) -> (sph_proto::StatusRecord, u64) {
    let (tx, rx) = mpsc::channel();
    let (steps, reported) = mpsc::channel::<(u64, Instant)>();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    std::thread::spawn(move || {
        while let Ok((step, _)) = reported.recv() {
            if cancel_after.is_some_and(|n| step >= n) {
                flag.store(true, Ordering::Relaxed);
            }
        }
    });
    std::thread::spawn(move || {
        let frames = Arc::new(AtomicU64::new(0));
        let mut watch = Watch {
            cancel,
            steps,
            frames: Arc::clone(&frames),
        };
        let outcome = run_job(
            JobSpec {
                case: &case,
                case_json: &json,
                recording: None,
                stop_after_steps: None,
                start: sph_runner::Start::Fresh,
                checkpoints: None,
            },
            &mut watch,
        );
        let _ = tx.send((outcome.status, frames.load(Ordering::Relaxed)));
    });
    rx.recv_timeout(limit)
        .expect("the job ends instead of staying at one step")
}

#[test]
fn a_frame_interval_below_the_rounding_of_t_no_longer_holds_the_job() {
    // It steps: a frame at t = 0 and after each of the 40 steps, then the step limit ends it.
    let (case, json) = tiny_interval_case();
    let (status, frames) = job_within(case, json, None, Duration::from_secs(120));
    assert_eq!(status.status, JobStatus::Failed, "{status:?}");
    assert_eq!(status.step, 40);
    assert!(
        status.error.as_deref().unwrap().contains("step limit 40"),
        "{status:?}"
    );
    assert_eq!(frames, 41);

    // And a cancel requested once it has stepped takes effect (it was never polled again).
    let (case, json) = tiny_interval_case();
    let (status, _) = job_within(case, json, Some(1), Duration::from_secs(120));
    assert_eq!(status.status, JobStatus::Cancelled, "{status:?}");
}
