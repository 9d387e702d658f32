//! Time-step stability (issue #6): a Courant sweep on sod_1d finds the largest stable Courant
//! number, and every run above it ends with `EngineError::Unstable`, never NaN frames.
//!
//! The preset `cases/extreme/sod_1d_cfl_1.json` is sod_1d at Courant number 1 with the
//! acceleration limit relaxed to factor 1, so that the Courant number alone sets the step
//! (with the default factor 0.25 the acceleration limit takes over above Courant ≈ 0.8 and every
//! allowed Courant number runs stably).

use serde_json::{json, Value};
use sph_engine::EngineError;
use sph_runner::{self as runner, Quiet, RunError};

fn preset() -> Value {
    let path = format!(
        "{}/../cases/extreme/sod_1d_cfl_1.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn run(cfl: f64) -> Result<runner::RunSummary, RunError> {
    let mut c = preset();
    c["time"]["cfl"] = json!(cfl);
    let case = sph_proto::parse_case(&c.to_string(), &Default::default()).unwrap();
    runner::run(&case, &mut Quiet)
}

#[test]
fn the_courant_sweep_finds_the_stability_edge_and_fails_loudly_beyond_it() {
    let sweep = [0.3, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0];
    let mut largest_stable = None;
    let mut first_unstable = None;
    for &cfl in &sweep {
        match run(cfl) {
            Ok(s) => {
                let l1 = s.shock_tube.unwrap().l1_density;
                println!(
                    "C = {cfl:.2}: stable, {} steps, energy drift {:+.2e}, L1(ρ) {l1:.5}",
                    s.steps,
                    s.energy_drift()
                );
                assert!(
                    first_unstable.is_none(),
                    "C = {cfl} runs although a smaller Courant number was unstable"
                );
                // Stable means the scheme's own accuracy: energy within the detector's 1 %.
                assert!(s.energy_drift().abs() < 1e-2);
                largest_stable = Some(cfl);
            }
            Err(RunError::Engine(e @ EngineError::Unstable { .. })) => {
                println!("C = {cfl:.2}: {e}");
                first_unstable.get_or_insert(cfl);
            }
            Err(e) => panic!("C = {cfl}: expected a stable run or Unstable, got {e}"),
        }
    }
    let edge = largest_stable.unwrap();
    println!("largest stable Courant number: {edge}");
    // The default 0.3 is stable with a wide margin, and Courant 1 (the largest the schema
    // allows) is past the edge: the sweep brackets it.
    assert!(edge >= 0.8, "edge {edge}");
    assert!(
        first_unstable.is_some(),
        "no unstable Courant number up to 1"
    );
}

#[test]
fn the_preset_at_courant_1_stops_on_energy_growth_before_any_nan() {
    match run(1.0) {
        Err(RunError::Engine(EngineError::Unstable { quantity, step, .. })) => {
            assert_eq!(quantity, "total energy");
            println!("Courant 1 stops at step {step}");
        }
        Err(e) => panic!("expected Unstable, got {e}"),
        Ok(s) => panic!(
            "expected Unstable, the run finished with drift {}",
            s.energy_drift()
        ),
    }
}
