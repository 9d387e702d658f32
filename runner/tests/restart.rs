//! Bit-exact restart: a run resumed from a checkpoint gives, from that step on, exactly the
//! diagnostics, the final frame and the final state (compared byte for byte as checkpoint
//! files) of the same run without the interruption, on every preset class, whatever the thread
//! counts before and after the restart (moving walls too). Writing checkpoints never changes a
//! run.

use std::time::Duration;

use sph_engine::Frame;
use sph_proto::DiagnosticsRecord;
use sph_runner::checkpoint::{Checkpoint, CheckpointDir};
use sph_runner::{run_with, Checkpointing, Observer, ObserverError, RunOptions, Start};

/// A preset with its particle spacing scaled by `coarsen` (so that the test runs in seconds).
fn preset(name: &str, coarsen: f64) -> (String, sph_proto::Case) {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let json = std::fs::read_to_string(path).unwrap();
    let mut case: serde_json::Value = serde_json::from_str(&json).unwrap();
    for block in case["particles"].as_array_mut().unwrap() {
        let s = block["spacing"].as_f64().unwrap();
        block["spacing"] = serde_json::json!(s * coarsen);
    }
    let json = case.to_string();
    let case = sph_proto::parse_case(&json, &Default::default()).unwrap();
    (json, case)
}

/// Every step's diagnostics and every frame.
#[derive(Default)]
struct Collect {
    diagnostics: Vec<DiagnosticsRecord>,
    frames: Vec<Frame<'static>>,
    checkpoints: Vec<u64>,
}

impl Observer for Collect {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.diagnostics.push(*d);
        Ok(())
    }
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames.push(f.to_owned_frame());
        Ok(())
    }
    fn on_checkpoint(&mut self, w: &sph_runner::checkpoint::Written, _t: f64) {
        self.checkpoints.push(w.step);
    }
}

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Runs `steps` steps; with `dir`, a checkpoint before every step (wall interval 0).
fn run(
    case: &(String, sph_proto::Case),
    steps: u64,
    dir: Option<&CheckpointDir>,
    start: Start,
    threads: usize,
) -> Collect {
    let mut out = Collect::default();
    on_threads(threads, || {
        run_with(
            &case.1,
            &mut out,
            RunOptions {
                stop_after_steps: Some(steps),
                start,
                checkpoints: dir.map(|dir| Checkpointing {
                    dir,
                    case_json: &case.0,
                    wall_interval: Some(Duration::ZERO),
                }),
            },
        )
        .unwrap()
    });
    out
}

fn bits(d: &DiagnosticsRecord) -> String {
    // Debug of f64 prints the shortest form that round-trips: equal strings, equal bits.
    format!("{d:?}")
}

fn assert_frames_equal(a: &Frame, b: &Frame) {
    assert_eq!(a.step, b.step);
    assert_eq!(a.t.to_bits(), b.t.to_bits());
    assert_eq!(a.x, b.x, "positions");
    assert_eq!(a.v, b.v, "velocities");
    assert_eq!(a.rho, b.rho);
    assert_eq!(a.p, b.p);
    assert_eq!(a.u, b.u);
    assert_eq!(a.h, b.h);
}

/// Runs `name` for `steps` uninterrupted, and again interrupted after `cut` steps and
/// restarted from the checkpoint at `cut − back`, on other thread counts.
fn restart_is_bit_exact(name: &str, coarsen: f64, steps: u64, cut: u64, back: u64) {
    let case = preset(name, coarsen);
    let plain = run(&case, steps, None, Start::Fresh, 1);
    let tmp = tempfile::tempdir().unwrap();
    let dir_a = CheckpointDir::new(tmp.path().join("a"), 1000);
    let written = run(&case, steps, Some(&dir_a), Start::Fresh, 2);
    // Writing checkpoints changes nothing.
    assert_eq!(plain.diagnostics.len() as u64, steps + 1);
    for (a, b) in plain.diagnostics.iter().zip(&written.diagnostics) {
        assert_eq!(
            bits(a),
            bits(b),
            "{name}: checkpoints changed step {}",
            a.step
        );
    }
    assert_frames_equal(plain.frames.last().unwrap(), written.frames.last().unwrap());

    // Interrupted after `cut` steps, then restarted from an earlier checkpoint.
    let dir_b = CheckpointDir::new(tmp.path().join("b"), 1000);
    let first_part = run(&case, cut, Some(&dir_b), Start::Fresh, 3);
    assert!(first_part.checkpoints.contains(&(cut - back)));
    let checkpoint =
        Checkpoint::read(&dir_b.file(cut - back, sph_runner::checkpoint::Kind::Rolling)).unwrap();
    assert_eq!(checkpoint.step(), cut - back);
    let resumed = run(
        &case,
        steps,
        Some(&dir_b),
        Start::Restart(Box::new(checkpoint)),
        1,
    );
    let from = (cut - back) as usize;
    assert_eq!(
        resumed.diagnostics.len(),
        plain.diagnostics.len() - from - 1,
        "{name}: steps after the checkpoint"
    );
    for (a, b) in plain.diagnostics[from + 1..]
        .iter()
        .zip(&resumed.diagnostics)
    {
        assert_eq!(bits(a), bits(b), "{name}: step {} after a restart", a.step);
    }
    assert_frames_equal(plain.frames.last().unwrap(), resumed.frames.last().unwrap());
    // The frames after the checkpoint are those of the uninterrupted run, at the same times.
    let t_from = plain.diagnostics[from].t;
    let later: Vec<_> = plain.frames.iter().filter(|f| f.t > t_from).collect();
    assert_eq!(
        later.len(),
        resumed.frames.len(),
        "{name}: frames after the restart"
    );
    for (a, b) in later.iter().zip(&resumed.frames) {
        assert_frames_equal(a, b);
    }
    // The final state, byte for byte: the last checkpoint each run wrote (before its last step).
    let last = steps - 1;
    let rolling = sph_runner::checkpoint::Kind::Rolling;
    let a = std::fs::read(dir_a.file(last, rolling)).unwrap();
    let b = std::fs::read(dir_b.file(last, rolling)).unwrap();
    assert!(
        a == b,
        "{name}: the state at step {last} differs after a restart"
    );
}

#[test]
fn gas_1d_with_both_switches() {
    restart_is_bit_exact("sod_1d_pysph", 2.0, 60, 40, 7);
}

#[test]
fn gas_3d_with_adaptive_h() {
    restart_is_bit_exact("sod_3d", 1.25, 12, 8, 3);
}

#[test]
fn liquid_2d_with_walls() {
    restart_is_bit_exact("dam_break_2d", 1.5, 80, 50, 11);
}

#[test]
fn edac_with_transport_velocity() {
    restart_is_bit_exact("taylor_green_2d", 2.0, 60, 30, 5);
}

#[test]
fn moving_walls() {
    restart_is_bit_exact("piston_wave_maker_2d", 2.0, 60, 40, 9);
}

#[test]
fn rotating_walls() {
    restart_is_bit_exact("rotating_paddle_2d", 2.0, 60, 40, 9);
}
