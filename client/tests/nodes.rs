//! `sph nodes` against a real standalone server: it lists itself, not as a cluster node, with
//! its address, slots, the job it runs (not the one waiting) and a fresh heartbeat.

use sph_e2e as common;

use std::process::{Command, Output};
use std::time::{Duration, Instant};

use sph_proto::{JobStatus, NodeList};

fn sph(server: &common::Server, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .arg("--server")
        .arg(&server.url)
        .args(args)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn node_list(server: &common::Server) -> NodeList {
    let o = sph(server, &["--json", "nodes"]);
    assert!(o.status.success(), "{}", text(&o));
    let lines: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(lines.len(), 1, "one JSON object: {lines:?}");
    serde_json::from_str(&lines[0]).unwrap()
}

/// The dam break preset, long enough (thousands of steps) to be running while it is listed.
fn long_case() -> String {
    let mut case: serde_json::Value =
        serde_json::from_str(&common::preset("dam_break_2d")).unwrap();
    case["output"]["frame_interval"] = 0.5.into();
    case.to_string()
}

#[test]
fn a_standalone_server_lists_itself_and_the_job_it_runs() {
    let server = common::Server::start_with(|c| c.max_jobs = 1);
    let address = server.url.trim_start_matches("http://").to_string();

    let idle = node_list(&server);
    assert!(!idle.cluster);
    assert_eq!(idle.nodes.len(), 1);
    let me = &idle.nodes[0];
    assert_eq!(
        (me.id.as_str(), me.address.as_str(), me.slots),
        ("standalone", address.as_str(), 1)
    );
    assert!(me.running.is_empty(), "{me:?}");

    // One job runs in the only slot, the second waits: only the first is listed as running.
    let running = server.submit(&long_case());
    let waiting = server.submit(&long_case());
    let deadline = Instant::now() + Duration::from_secs(60);
    while server.job(&running.id).status != JobStatus::Running {
        assert!(Instant::now() < deadline, "the job did not start");
        std::thread::sleep(Duration::from_millis(20));
    }
    let busy = node_list(&server);
    assert_eq!(busy.nodes[0].running, vec![running.id.clone()], "{busy:?}");

    let table = sph(&server, &["nodes"]);
    assert!(table.status.success(), "{}", text(&table));
    let out = String::from_utf8_lossy(&table.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("standalone server"), "{out}");
    for column in ["NODE", "ADDRESS", "SLOTS", "RUNNING", "HEARTBEAT", "JOBS"] {
        assert!(lines[1].contains(column), "{out}");
    }
    let row = lines[2];
    assert!(
        row.starts_with("standalone") && row.contains(&address),
        "{out}"
    );
    assert!(
        row.ends_with(&running.id) && !row.contains(&waiting.id),
        "{out}"
    );
    // The standalone server stamps its heartbeat when asked: a fraction of a second ago.
    let age: f64 = row
        .split("  ")
        .find_map(|cell| cell.trim().strip_suffix(" s ago"))
        .unwrap_or_else(|| panic!("no heartbeat age in {row:?}"))
        .parse()
        .unwrap();
    assert!((-1.0..5.0).contains(&age), "{out}");

    for id in [&waiting.id, &running.id] {
        let c = sph(&server, &["cancel", id]);
        assert!(c.status.success(), "{}", text(&c));
    }
}

#[test]
fn nodes_needs_the_servers_token() {
    let server = common::Server::start_with(|c| c.token = Some("nodes-s3cret".into()));
    let refused = sph(&server, &["nodes"]);
    assert_eq!(refused.status.code(), Some(1), "{}", text(&refused));
    assert!(text(&refused).contains("401"), "{}", text(&refused));
    let o = sph(&server, &["--token", "nodes-s3cret", "--json", "nodes"]);
    assert!(o.status.success(), "{}", text(&o));
    let list: NodeList = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(list.nodes.len(), 1);
}
