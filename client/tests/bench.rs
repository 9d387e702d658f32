//! `sph bench`: the shape of its report (never its timings, which depend on the machine).

use std::process::{Command, Output};

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("sph runs")
}

fn dir(tag: &str) -> String {
    std::env::temp_dir()
        .join(format!("sph-bench-{}-{tag}", std::process::id()))
        .display()
        .to_string()
}

#[test]
fn json_rows_carry_rates_phases_and_memory_for_every_thread_count() {
    let d = dir("json");
    let o = sph(&[
        "--json",
        "bench",
        "sod_1d",
        "--particles",
        "300",
        "--steps",
        "5",
        "--threads",
        "1,2",
        "--dir",
        &d,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert_eq!(rows.len(), 2, "one row per thread count");
    for (row, threads) in rows.iter().zip([1, 2]) {
        assert_eq!(row["threads"], threads);
        assert_eq!(row["steps"], 5);
        assert_eq!(row["case"], "sod_1d");
        // Scaled from 450 to about 300 particles by refining the spacing.
        let n = row["fluid_particles"].as_u64().unwrap();
        assert!((250..=350).contains(&n), "{n} particles");
        for k in [
            "particle_steps_per_second",
            "fluid_particle_steps_per_second",
            "pair_interactions_per_second",
            "ns_per_pair",
            "bytes_per_particle",
        ] {
            let v = row[k].as_f64().unwrap_or(-1.0);
            assert!(v > 0.0 && v.is_finite(), "{k} = {}", row[k]);
        }
        let phases: Vec<&str> = row["phase_seconds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p[0].as_str().unwrap())
            .collect();
        assert_eq!(
            phases,
            [
                "neighbour_search",
                "density",
                "walls",
                "forces",
                "integration",
                "diagnostics",
                "recording"
            ]
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_table_has_a_header_and_one_row_per_run() {
    let d = dir("table");
    let o = sph(&[
        "bench",
        "dam_break_2d",
        "--particles",
        "500",
        "--steps",
        "3",
        "--threads",
        "1",
        "--dir",
        &d,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines[0].starts_with("cpu: "), "the machine first: {out}");
    assert!(lines[1].contains("all p-s/s") && lines[1].contains("ns/pair"));
    assert!(lines[2].starts_with("dam_break_2d"), "{out}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_options_are_usage_errors() {
    let d = dir("bad");
    for args in [
        vec!["bench", "sod_1d", "--threads", "0"],
        vec!["bench", "no_such_preset"],
        vec!["bench", "sod_1d", "--steps", "0"],
    ] {
        let mut a = args.clone();
        a.extend(["--dir", &d]);
        let o = sph(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
