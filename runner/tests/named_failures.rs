//! Valid cases that cannot run to the end fail with an error naming the quantity and the step,
//! never "succeeded" with garbage and never a panic (issue #12).

use sph_proto::{parse_case, JobStatus, Limits};
use sph_runner::{run_job, JobSpec, Quiet};

fn preset(name: &str) -> serde_json::Value {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_non_finite_energy_fails_the_run_naming_it() {
    // dam_break_2d at spacing 0.1 with Tait γ = 200: ρ0^(γ−1) overflows in the elastic energy,
    // so the internal and total energy were null in every record of a "succeeded" job, and the
    // server's readers then answered 500.
    let mut json = preset("dam_break_2d");
    json["particles"][0]["spacing"] = serde_json::json!(0.1);
    json["physics"]["eos"]["tait"]["gamma"] = serde_json::json!(200.0);
    let text = json.to_string();
    let case = parse_case(&text, &Limits::default()).expect("a valid case");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stiff.mcap");
    let outcome = run_job(
        JobSpec {
            case: &case,
            case_json: &text,
            recording: Some(&path),
            stop_after_steps: None,
        },
        &mut Quiet,
    );
    assert_eq!(outcome.status.status, JobStatus::Failed, "{outcome:?}");
    let error = outcome.status.error.unwrap();
    assert!(
        error.starts_with("step 0: the internal energy is not finite (NaN)"),
        "{error}"
    );
    // The recording ends with the same failure, and holds no garbage diagnostics.
    let r = sph_runner::recording::read(&path).unwrap();
    assert_eq!(r.statuses.last().unwrap().error.as_deref(), Some(&error[..]));
    for d in &r.diagnostics {
        assert!(d.internal_energy.is_finite() && d.total_energy.is_finite());
    }
}
