//! The `sph` CLI against a real server: submit --follow, status, list, download, replay, plot,
//! cancel, and readable errors.

use sph_e2e as common;

use std::process::{Command, Output};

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

#[test]
fn submit_follow_then_download_replay_and_plot() {
    let server = common::Server::start();
    let case = common::repo().join("cases/sod_1d.json");
    let o = sph(
        &server,
        &["--json", "submit", case.to_str().unwrap(), "--follow"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let last = lines.last().unwrap();
    assert_eq!(last["type"], "status");
    assert_eq!(last["status"], "succeeded");
    let diag: Vec<u64> = lines
        .iter()
        .filter(|l| l["type"] == "diagnostics")
        .map(|l| l["step"].as_u64().unwrap())
        .collect();
    assert_eq!(diag, (0..diag.len() as u64).collect::<Vec<_>>());

    let list = sph(&server, &["--json", "list"]);
    let job: serde_json::Value = serde_json::from_str(
        String::from_utf8_lossy(&list.stdout)
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    let id = job["id"].as_str().unwrap().to_string();
    assert_eq!(job["status"], "succeeded");
    let st = sph(&server, &["status", &id]);
    assert!(st.status.success() && text(&st).contains("succeeded"));

    let file = server.data.path().join("cli.mcap");
    let dl = sph(&server, &["download", &id, "-o", file.to_str().unwrap()]);
    assert!(dl.status.success(), "{}", text(&dl));

    // Replay the file and the job: the same diagnostics as the live stream.
    for source in [file.to_str().unwrap(), id.as_str()] {
        let r = sph(&server, &["--json", "replay", source, "--speed", "0"]);
        assert!(r.status.success(), "{}", text(&r));
        let steps: Vec<u64> = String::from_utf8_lossy(&r.stdout)
            .lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
            .filter(|l| l["type"] == "diagnostics")
            .map(|l| l["step"].as_u64().unwrap())
            .collect();
        assert_eq!(steps, diag, "replay of {source}");
    }

    let png = server.data.path().join("sod.png");
    let p = sph(
        &server,
        &["plot", file.to_str().unwrap(), "-o", png.to_str().unwrap()],
    );
    assert!(p.status.success(), "{}", text(&p));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));

    // A finished job cannot be cancelled: exit 1 with the server's reason on one line.
    let c = sph(&server, &["cancel", &id]);
    assert_eq!(c.status.code(), Some(1));
    assert!(text(&c).contains("409"), "{}", text(&c));
}

#[test]
fn server_side_errors_are_one_readable_line() {
    let server = common::Server::start();
    let o = sph(&server, &["status", "no-such-job"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("404"));
    // No server at all.
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["--server", "http://127.0.0.1:1", "list"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot reach"));
}

#[test]
fn sph_run_writes_the_same_layout_as_the_server() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sod.mcap");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            common::repo().join("cases/sod_1d.json").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!dir.path().join("sod.mcap.partial").exists());
    let local = sph_runner::recording::read(&out).unwrap();
    assert_eq!(local.frames[0].x.len(), 450);

    let server = common::Server::start();
    let job = server.submit(&common::preset("sod_1d"));
    server.wait(&job.id);
    let remote = sph_runner::recording::read(&server.download(&job.id)).unwrap();
    // One code path: bit-identical diagnostics and frames.
    assert_eq!(local.diagnostics, remote.diagnostics);
    assert_eq!(local.frames, remote.frames);
}

#[test]
fn the_cli_sends_its_token_for_requests_and_streams() {
    let server = common::Server::start_with(|c| c.token = Some("cli-s3cret".into()));
    let case = common::repo().join("cases/sod_1d.json");
    // Without the token even a read is refused: exit 1, one line naming the 401.
    let o = sph(&server, &["list"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("401"), "{}", text(&o));
    // With it, submit --follow reads the stream (WebSocket) to the end.
    let o = sph(
        &server,
        &[
            "--token",
            "cli-s3cret",
            "--json",
            "submit",
            case.to_str().unwrap(),
            "--follow",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let last: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&o.stdout).lines().last().unwrap()).unwrap();
    assert_eq!(last["status"], "succeeded");
    let o = sph(&server, &["--token", "cli-s3cret", "--json", "list"]);
    assert!(o.status.success(), "{}", text(&o));
    let job: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&o.stdout).lines().next().unwrap()).unwrap();
    let id = job["id"].as_str().unwrap();
    let o = sph(&server, &["--token", "cli-s3cret", "--json", "watch", id]);
    assert!(o.status.success(), "{}", text(&o));
    let o = sph(&server, &["watch", id]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    // The token from a file, its newline ignored.
    let file = server.data.path().join("token");
    std::fs::write(&file, "cli-s3cret\n").unwrap();
    let o = sph(
        &server,
        &["--token-file", file.to_str().unwrap(), "status", id],
    );
    assert!(o.status.success(), "{}", text(&o));
    std::fs::write(&file, "").unwrap();
    let o = sph(
        &server,
        &["--token-file", file.to_str().unwrap(), "status", id],
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("holds no token"), "{}", text(&o));
}

/// Not a test of its own: the `sphd` that `common::ChildSphd` runs in a child process (this
/// binary run again), which a test can kill; a no-op in the test run itself.
#[test]
fn child_sphd() {
    common::serve_if_child();
}

/// The dam break preset (about 3300 steps), killed in the middle, with a checkpoint every
/// 0.01 s (about 55 steps) to resume from. (Run on to t = 1.0 it fails at step 5648, resumed
/// or not: a particle crosses the wall particles.)
fn long_dam_break() -> String {
    let mut case: serde_json::Value =
        serde_json::from_str(&common::preset("dam_break_2d")).unwrap();
    case["output"]["frame_interval"] = 0.5.into();
    case["output"]["checkpoint_interval"] = 0.01.into();
    case.to_string()
}

#[test]
fn watch_sees_every_step_once_across_a_server_restart() {
    use std::io::{BufRead, BufReader, Read};
    use std::process::Stdio;
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    let data = tempfile::tempdir().unwrap();
    let port = common::free_port();
    let sphd = common::ChildSphd::spawn("child_sphd", data.path(), port);
    let r = reqwest::blocking::Client::new()
        .post(format!("{}/v1/jobs", sphd.url))
        .body(long_dam_break())
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 202);
    let job: sph_proto::JobInfo = r.json().unwrap();

    let mut watcher = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["--server", &sphd.url, "--json", "watch", &job.id])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (tx, lines) = mpsc::channel();
    let stdout = watcher.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            if tx.send(line.unwrap()).is_err() {
                break;
            }
        }
    });
    let mut stderr = watcher.stderr.take().unwrap();
    let stderr = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stderr.read_to_string(&mut text);
        text
    });
    let step_of = |line: &str| -> Option<u64> {
        let m: serde_json::Value = serde_json::from_str(line).unwrap();
        (m["type"] == "diagnostics").then(|| m["step"].as_u64().unwrap())
    };

    // Kill the server once the watcher has seen a few steps, and start another on its port.
    let deadline = Instant::now() + Duration::from_secs(180);
    let mut seen = Vec::new();
    while seen.iter().filter_map(|l: &String| step_of(l)).count() < 150 {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) => seen.push(line),
            Err(e) => panic!("the watcher saw {} lines: {e}", seen.len()),
        }
    }
    let before_crash = seen.len();
    sphd.kill();
    let sphd = common::ChildSphd::spawn("child_sphd", data.path(), port);

    // The watcher goes on to the job's terminal status, then exits.
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) => seen.push(line),
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
            Err(e) => {
                let _ = watcher.kill();
                panic!("the watcher did not end: {e}; {} lines", seen.len());
            }
        }
    }
    let exit = loop {
        if let Some(exit) = watcher.try_wait().unwrap() {
            break exit;
        }
        assert!(Instant::now() < deadline, "the watcher did not exit");
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = stderr.join().unwrap();
    let after = reqwest::blocking::get(format!("{}/v1/jobs/{}", sphd.url, job.id))
        .unwrap()
        .json::<sph_proto::JobInfo>()
        .unwrap();

    assert!(
        stderr.contains("connection lost; reconnecting (attempt 1)"),
        "{stderr}"
    );
    assert!(seen.len() > before_crash, "nothing after the restart");
    // Every step exactly once, in order, from 0.
    let steps: Vec<u64> = seen.iter().filter_map(|l| step_of(l)).collect();
    assert_eq!(steps, (0..steps.len() as u64).collect::<Vec<_>>());
    // Each status once, the terminal one last: the job's status after the restart.
    let statuses: Vec<serde_json::Value> = seen
        .iter()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|m| m["type"] == "status")
        .collect();
    let last: serde_json::Value = serde_json::from_str(seen.last().unwrap()).unwrap();
    assert_eq!(last["type"], "status", "{last}");
    assert_eq!(last["status"], after.status.as_str());
    assert!(after.status.is_terminal(), "{after:?}");
    for (i, s) in statuses.iter().enumerate() {
        assert!(!statuses[..i].contains(s), "{s} twice");
    }
    assert_eq!(statuses[0]["status"], "queued");
    // The job resumed from a checkpoint after the crash and ran to its end; the watcher saw
    // all of it, the steps computed again once.
    assert_eq!(after.status, sph_proto::JobStatus::Succeeded, "{after:?}");
    assert_eq!(after.resumed.len(), 1, "{after:?}");
    assert!(exit.success(), "{stderr}");
    assert_eq!(steps.last(), Some(&after.step));
}

/// A short dam break with a checkpoint every 0.05 s, written to a file.
fn short_dam_break(dir: &std::path::Path, end: f64) -> std::path::PathBuf {
    let mut case: serde_json::Value =
        serde_json::from_str(&common::preset("dam_break_2d")).unwrap();
    case["time"]["end"] = end.into();
    case["output"] = serde_json::json!({"frame_interval": 0.05, "checkpoint_interval": 0.05});
    let path = dir.join(format!("dam_break_{end}.json"));
    std::fs::write(&path, case.to_string()).unwrap();
    path
}

#[test]
fn continue_and_submit_from_a_state() {
    let server = common::Server::start();
    let case = short_dam_break(server.data.path(), 0.1);
    let o = sph(
        &server,
        &["--json", "submit", case.to_str().unwrap(), "--follow"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let list = sph(&server, &["--json", "list"]);
    let job: serde_json::Value = serde_json::from_str(
        String::from_utf8_lossy(&list.stdout)
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    let id = job["id"].as_str().unwrap().to_string();

    let o = sph(
        &server,
        &["--json", "continue", &id, "--end", "0.15", "--follow"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let last: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&o.stdout).lines().last().unwrap()).unwrap();
    assert_eq!(
        (last["status"].as_str(), last["t"].as_f64()),
        (Some("succeeded"), Some(0.15))
    );
    // An end it has passed: one line naming the field, exit 2 (the server's 422).
    let o = sph(&server, &["continue", &id, "--end", "0.05"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("/end"), "{}", text(&o));

    let from = format!("{id}@0.05");
    let o = sph(
        &server,
        &[
            "--json",
            "submit",
            case.to_str().unwrap(),
            "--from",
            &from,
            "--follow",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let first: serde_json::Value = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .find(|m| m["type"] == "diagnostics")
        .unwrap();
    assert!(
        first["step"].as_u64().unwrap() > 0,
        "starts at the source's state: {first}"
    );
    let o = sph(
        &server,
        &["submit", case.to_str().unwrap(), "--from", "nonsense"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--from"), "{}", text(&o));
}

#[test]
fn run_resumes_locally_from_a_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_dam_break(dir.path(), 0.1);
    let checkpoints = dir.path().join("ck");
    let out = dir.path().join("run.csv");
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_sph"))
            .args(args)
            .output()
            .unwrap()
    };
    let o = run(&[
        "run",
        case.to_str().unwrap(),
        "--checkpoints",
        checkpoints.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let whole = std::fs::read_to_string(&out).unwrap();
    let mut kept: Vec<_> = std::fs::read_dir(&checkpoints)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .starts_with("state-")
        })
        .collect();
    kept.sort();
    assert!(!kept.is_empty());
    // From the checkpoint at t = 0.05: the same final state as the whole run.
    let resumed = dir.path().join("resumed.csv");
    let o = run(&[
        "run",
        case.to_str().unwrap(),
        "--resume",
        kept[0].to_str().unwrap(),
        "-o",
        resumed.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(&resumed).unwrap(), whole);
    // Another particle set: exit 2, one line naming the field.
    let mut other: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&case).unwrap()).unwrap();
    other["particles"][0]["spacing"] = 0.04.into();
    let other_path = dir.path().join("other.json");
    std::fs::write(&other_path, other.to_string()).unwrap();
    let o = run(&[
        "run",
        other_path.to_str().unwrap(),
        "--resume",
        kept[0].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("/particles"), "{}", text(&o));
    // A damaged checkpoint: exit 1, naming why.
    let mut bytes = std::fs::read(&kept[0]).unwrap();
    let at = bytes.len() / 2;
    bytes[at] ^= 1;
    let damaged = dir.path().join("damaged.sphc");
    std::fs::write(&damaged, bytes).unwrap();
    let o = run(&[
        "run",
        case.to_str().unwrap(),
        "--resume",
        damaged.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("checksum"), "{}", text(&o));
}
