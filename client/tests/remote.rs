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
