//! `sph study`: the product of variants, run locally and on a server, and its reports.

use std::process::Command;

fn sph(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .unwrap()
}

fn sod() -> String {
    format!("{}/../cases/sod_1d.json", env!("CARGO_MANIFEST_DIR"))
}

fn rows(dir: &std::path::Path) -> Vec<serde_json::Value> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    v["variants"].as_array().unwrap().clone()
}

#[test]
fn a_local_study_measures_every_variant_and_writes_the_reports() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = sph(&[
        "study",
        &sod(),
        "--vary",
        "resolution=1,2",
        "--vary",
        "/physics/conductivity=none,{\"price2008\":{}}",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "study.json",
        "study.csv",
        "study.md",
        "pareto.svg",
        "convergence.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let rows = rows(&out);
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r["status"], "succeeded");
        assert!(r["errors"]["l1_density"].as_f64().unwrap() > 0.0);
        assert!(r["wall_seconds"].as_f64().unwrap() > 0.0);
        assert!(r["peak_rss_bytes"].as_u64().unwrap() > 0);
    }
    // Refining the spacing lowers the error for each conductivity setting (the convergence
    // the Sod tests demand, ≥ 1.5× per halving).
    for k in 0..2 {
        let (c, f) = (
            rows[k]["errors"]["l1_density"].as_f64().unwrap(),
            rows[k + 2]["errors"]["l1_density"].as_f64().unwrap(),
        );
        assert!(c / f >= 1.5, "{c} → {f}");
    }
    assert!(rows.iter().any(|r| r["pareto"] == true));
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(md.contains("Convergence order"));
    assert_eq!(
        std::fs::read_to_string(out.join("study.csv"))
            .unwrap()
            .lines()
            .count(),
        5
    );
}

#[test]
fn a_remote_study_gives_the_same_errors_as_a_local_one() {
    let server = sph_e2e::Server::start();
    let dir = tempfile::tempdir().unwrap();
    let (local, remote) = (dir.path().join("local"), dir.path().join("remote"));
    let args = |out: &std::path::Path| {
        vec![
            "study".to_string(),
            sod(),
            "--vary".into(),
            "/sph/integrator=verlet_dkd,leapfrog_kdk".into(),
            "-o".into(),
            out.display().to_string(),
        ]
    };
    let o = sph(&args(&local).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = args(&remote);
    r.extend(["--remote".into(), "--server".into(), server.url.clone()]);
    let o = sph(&r.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // One engine, deterministic: the same numbers either way.
    for (a, b) in rows(&local).iter().zip(rows(&remote).iter()) {
        assert_eq!(a["errors"], b["errors"]);
        assert_eq!(a["steps"], b["steps"]);
    }
}

#[test]
fn a_bad_vary_is_a_usage_error_naming_it() {
    let o = sph(&["study", &sod(), "--vary", "sph/kernel=x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("JSON pointer"));
    let o = sph(&[
        "study",
        &sod(),
        "--vary",
        "/sph/kernel=no_such_kernel",
        "-o",
        "/tmp/sph-study-bad",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("/sph/kernel"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn a_remote_study_branches_every_variant_from_one_state() {
    let server = sph_e2e::Server::start();
    let dir = tempfile::tempdir().unwrap();
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sod()).unwrap()).unwrap();
    case["output"]["checkpoint_interval"] = serde_json::json!(0.05);
    let path = dir.path().join("sod.json");
    std::fs::write(&path, case.to_string()).unwrap();
    let path = path.to_str().unwrap();
    let o = sph(&[
        "--server",
        &server.url,
        "--json",
        "submit",
        path,
        "--follow",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let source_steps = lines.last().unwrap()["step"].as_u64().unwrap();
    let o = sph(&["--server", &server.url, "--json", "list"]);
    let job: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&o.stdout).lines().next().unwrap()).unwrap();
    let from = format!("{}@0.1", job["id"].as_str().unwrap());
    let out = dir.path().join("branched");
    let vary = "/physics/viscosity/monaghan1997/alpha=0.5,1.0";
    let o = sph(&[
        "study",
        path,
        "--vary",
        vary,
        "-o",
        out.to_str().unwrap(),
        "--remote",
        "--server",
        &server.url,
        "--from",
        &from,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = rows(&out);
    assert_eq!(rows.len(), 2);
    for row in &rows {
        // Each variant took only the steps after the source's state at t = 0.1.
        let steps = row["steps"].as_u64().unwrap();
        assert!(
            steps > 0 && steps < source_steps * 3 / 4,
            "{steps} of {source_steps}: {row}"
        );
    }
    // Without --remote there is no job to branch from.
    let o = sph(&["study", path, "--vary", vary, "--from", &from]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--remote"));
}
