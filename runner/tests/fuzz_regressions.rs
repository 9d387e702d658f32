//! Every input that made a fuzz target (`fuzz/`) crash or hang, kept as a case in
//! `tests/fuzz_regressions/` and run as the `case_run` target runs it: validated with small
//! limits, then 5 steps. Each must end, with finite diagnostics or a named error, within a
//! bound far above what a few hundred particles need (a hang fails the test instead of
//! blocking it).

use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

use sph_proto::{parse_case, Limits};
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

#[test]
fn every_fuzz_finding_ends_with_a_result_or_a_named_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no cases in {}", dir.display());
    for path in cases {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        run_within_bound(&name, std::fs::read_to_string(&path).unwrap());
    }
}
