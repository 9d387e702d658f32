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
            start: sph_runner::Start::Fresh,
            checkpoints: None,
        },
        &mut Quiet,
    );
    assert_eq!(
        outcome.status.status,
        JobStatus::Failed,
        "{:?}",
        outcome.status
    );
    let error = outcome.status.error.unwrap();
    assert!(
        error.starts_with("step 0: the internal energy is not finite (NaN)"),
        "{error}"
    );
    // The recording ends with the same failure, and holds no garbage diagnostics.
    let r = sph_runner::recording::read(&path).unwrap();
    assert_eq!(
        r.statuses.last().unwrap().error.as_deref(),
        Some(&error[..])
    );
    for d in &r.diagnostics {
        assert!(d.internal_energy.is_finite() && d.total_energy.is_finite());
    }
}

#[test]
fn a_gas_in_a_solid_box_under_gravity_starts() {
    // Found by the property test (random_cases.rs): the wall particles at the top of the box
    // extrapolate a tension, held at P = 0, and took the density of a gas at P = 0 (the
    // smallest float): their P/ρ² was 0/0, NaN in the forces of their fluid neighbours ("step 2:
    // particle 90 has a non-finite position"; at step 0 in other draws). (Such a gas, ρ|g|H ≫ P, then falls and later crosses the bottom wall,
    // which is named: "left the domain".)
    let text = serde_json::json!({
        "name": "gas_box",
        "dimension": 2,
        "domain": { "min": [0.0, 0.0], "max": [0.5, 0.5], "boundaries": ["solid", "solid"] },
        "particles": [{ "box": { "min": [0.0, 0.0], "max": [0.5, 0.5] }, "spacing": 0.05,
                        "density": 1.0, "pressure": 1.0 }],
        "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } }, "gravity": [0.0, -9.81] },
        "time": { "end": 1.0 }
    })
    .to_string();
    let case = parse_case(&text, &Limits::default()).expect("a valid case");
    let outcome = run_job(
        JobSpec {
            case: &case,
            case_json: &text,
            recording: None,
            stop_after_steps: Some(3),
            start: sph_runner::Start::Fresh,
            checkpoints: None,
        },
        &mut Quiet,
    );
    assert_eq!(
        (outcome.status.status, outcome.status.step),
        (JobStatus::Succeeded, 3),
        "{:?}",
        outcome.status
    );
    assert!(outcome.summary.unwrap().last.total_energy.is_finite());
}
