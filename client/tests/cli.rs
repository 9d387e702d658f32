//! The `sph` binary as a user drives it: exit codes and one readable line per failure.

use std::process::{Command, Output};

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("sph runs")
}

fn preset(name: &str) -> String {
    format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

/// Writes the sod_1d preset changed by `edit` to a temporary file.
fn variant(tag: &str, edit: impl FnOnce(&mut serde_json::Value)) -> std::path::PathBuf {
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(preset("sod_1d")).unwrap()).unwrap();
    edit(&mut case);
    let path = std::env::temp_dir().join(format!("sph-cli-{}-{tag}.json", std::process::id()));
    std::fs::write(&path, case.to_string()).unwrap();
    path
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn validate_accepts_every_preset() {
    for name in ["sod_1d", "sod_2d", "sod_3d"] {
        let o = sph(&["validate", &preset(name)]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("valid"));
    }
}

#[test]
fn an_invalid_case_exits_2_with_one_line_naming_the_field() {
    let bad = variant("neg-spacing", |c| {
        c["particles"][1]["spacing"] = (-0.01).into()
    });
    for cmd in ["validate", "run"] {
        let o = sph(&[cmd, bad.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{cmd}");
        let err = stderr(&o);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("/particles/1/spacing: must be > 0, got -0.01"),
            "{err}"
        );
    }
}

#[test]
fn an_unknown_key_is_named() {
    let bad = variant("unknown", |c| c["time"]["ends"] = 0.1.into());
    let o = sph(&["validate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("/time/ends") && err.contains("unknown field"),
        "{err}"
    );
}

#[test]
fn a_missing_file_or_bad_arguments_exit_2() {
    assert_eq!(
        sph(&["run", "/nonexistent/case.json"]).status.code(),
        Some(2)
    );
    assert_eq!(sph(&["run"]).status.code(), Some(2));
    assert_eq!(sph(&["frobnicate"]).status.code(), Some(2));
}

#[test]
fn a_run_with_a_far_too_large_fixed_step_fails_loudly_with_exit_1() {
    // 0.01 is ~35× the CFL step of the preset: the run must stop with the step, the particle and
    // the quantity, not produce NaN.
    let bad = variant("big-dt", |c| c["time"]["dt"] = 0.01.into());
    let o = sph(&["run", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("unstable") && err.contains("step ") && err.contains("particle "),
        "{err}"
    );
}

#[test]
fn run_prints_the_summary_and_writes_the_final_state() {
    let out = std::env::temp_dir().join(format!("sph-cli-{}-final.csv", std::process::id()));
    let o = sph(&[
        "run",
        &preset("sod_1d"),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(summary["particles"], 450);
    assert!(summary["shock_tube"]["l1_density"].as_f64().unwrap() <= 0.0045);
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 451);
    assert!(csv.starts_with("x,y,z,vx,vy,vz,rho,p,u,h,m"));
}

#[test]
fn run_reports_the_errors_against_a_liquid_reference() {
    // Couette flow: the case declares its series solution, and `sph run` measures against it
    // (the profile bar of issue #4 is 2 % of the peak).
    let o = sph(&["--json", "run", &preset("couette_2d")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(s["reference"], "couette");
    assert_eq!(s["primary_error"], "profile_max_over_peak");
    let e = s["errors"]["profile_max_over_peak"].as_f64().unwrap();
    assert!(e < 0.02, "profile error {e}");
}

#[test]
fn validate_reads_the_geometry_a_case_names_beside_it() {
    // The preset names geometry/cylinder.stl, relative to cases/.
    let o = sph(&["validate", &preset("dam_break_cylinder_3d")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("4104 fluid, 636 wall"), "{out}");
    // A mesh file that is not there, and one that is not closed (a lone triangle).
    let dir = tempfile::tempdir().unwrap();
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(preset("dam_break_cylinder_3d")).unwrap())
            .unwrap();
    case["particles"][2]["region"]["mesh"]["geometry"] = "open.stl".into();
    let path = dir.path().join("case.json");
    std::fs::write(&path, case.to_string()).unwrap();
    let o = sph(&["validate", path.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("geometry file open.stl"),
        "{}",
        stderr(&o)
    );
    std::fs::write(
        dir.path().join("open.stl"),
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
         endloop\nendfacet\nendsolid t\n",
    )
    .unwrap();
    let o = sph(&["validate", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("/geometry/open.stl: is not closed"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_box_that_is_not_a_whole_number_of_spacings_reports_what_it_fills() {
    let path = variant("fills", |c| {
        c["domain"]["max"] = serde_json::json!([0.503]);
        c["particles"][1]["box"]["max"] = serde_json::json!([0.503]);
    });
    let o = sph(&["validate", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("block 1 fills [0, 0.5] of its box [0, 0.503] along axis 0"),
        "{out}"
    );
}

/// Output into a pipe nobody reads (`sph schema | head -1` once head has gone): the command
/// ends quietly with the status of a process killed by SIGPIPE, without a panic's message.
/// The pipe's reader is closed before the command starts, so every write fails.
#[test]
fn a_closed_output_ends_the_command_quietly() {
    for args in [&["schema"][..], &["validate", &preset("sod_1d")][..]] {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_sph"))
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("sph runs");
        assert_eq!(out.status.code(), Some(141), "{args:?}: {}", stderr(&out));
        assert!(
            !stderr(&out).contains("panicked"),
            "{args:?}: {}",
            stderr(&out)
        );
    }
}
