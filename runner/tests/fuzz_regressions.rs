//! Every input that made a fuzz target (`fuzz/`) crash or hang, kept in `tests/fuzz_regressions/`:
//! cases (`.json`) are run as the `case_run` target runs them, validated with small limits, then
//! 5 steps, and must end with finite diagnostics or a named error within a bound far above what
//! a few hundred particles need (a hang fails the test instead of blocking it); recordings
//! (`.mcap`) are read, read leniently and recovered as `recording_read` does, and must give a
//! result or an error, never a panic or an abort.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use sph_proto::{parse_case, Limits};
use sph_runner::recording;
use sph_runner::{run_steps, Quiet};

/// The fuzz target runs ≤ 1,500 particles for 5 steps: milliseconds; a minute means a hang.
const BOUND: Duration = Duration::from_secs(60);

fn run_within_bound(name: &str, json: String) {
    let (tx, rx) = mpsc::channel();
    let name_owned = name.to_string();
    std::thread::spawn(move || {
        let limits = Limits {
            max_particles: 1_500,
            ..Limits::default()
        };
        let outcome = match parse_case(&json, &limits) {
            Err(e) => format!("refused: {e}"),
            Ok(case) => match run_steps(&case, &mut Quiet, Some(5)) {
                Ok(s) => {
                    assert!(
                        s.last.total_energy.is_finite() && s.last.t.is_finite(),
                        "{name_owned}: {:?}",
                        s.last
                    );
                    format!("{} steps", s.steps)
                }
                Err(e) => {
                    assert!(!e.to_string().is_empty(), "{name_owned}: an unnamed error");
                    format!("failed: {e}")
                }
            },
        };
        let _ = tx.send(outcome);
    });
    match rx.recv_timeout(BOUND) {
        Ok(outcome) => println!("{name}: {outcome}"),
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("{name}: still running after {BOUND:?}"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("{name}: the run panicked"),
    }
}

/// The findings with extension `ext`, sorted.
fn findings(ext: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut found: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    found.sort();
    assert!(!found.is_empty(), "no .{ext} in {}", dir.display());
    found
}

fn name(path: &Path) -> String {
    path.file_name().unwrap().to_string_lossy().into_owned()
}

#[test]
fn every_fuzzed_case_ends_with_a_result_or_a_named_error() {
    for path in findings("json") {
        run_within_bound(&name(&path), std::fs::read_to_string(&path).unwrap());
    }
}

#[test]
fn every_fuzzed_recording_reads_to_a_result_or_an_error() {
    for path in findings("mcap") {
        let dir = tempfile::tempdir().unwrap();
        let copy = dir.path().join("recording.mcap");
        std::fs::copy(&path, &copy).unwrap();
        let strict = recording::read(&copy).map(|r| r.diagnostics.len());
        let lenient = recording::for_each_message_lenient(&copy, |_, _| ControlFlow::Continue(()));
        let partial = dir.path().join("recording.mcap.partial");
        std::fs::rename(&copy, &partial).unwrap();
        let recovered = recording::recover(&partial, "fuzz").map(|r| {
            recording::read(&r.path).expect("a recovered recording reads back");
            r.messages
        });
        println!(
            "{}: read {strict:?}, lenient {lenient:?}, recovered {recovered:?}",
            name(&path)
        );
    }
}
