//! Jobs survive a restart of the server; jobs interrupted by a crash are failed "interrupted"
//! and their partial recordings recovered.

mod common;

use std::fs;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use common::{config, final_status, steps, watch, Server, SMALL_CASE};
use reqwest::StatusCode;
use sph_proto::{JobInfo, JobList, JobStatus, StreamMessage};

#[tokio::test]
async fn jobs_survive_a_restart() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    let before = server.wait_finished(&job.id).await;
    let diagnostics = server.diagnostics(&job.id).await;
    let recording_url = format!("/v1/jobs/{}/recording", job.id);
    let recording = server
        .http
        .get(server.url(&recording_url))
        .send()
        .await
        .unwrap();
    let recording = recording.bytes().await.unwrap();
    server.stop().await;

    let server = Server::start(config(data.path())).await;
    let list: JobList = server
        .http
        .get(server.url("/v1/jobs"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(list.jobs, std::slice::from_ref(&before));
    assert_eq!(server.job(&job.id).await, before);
    assert_eq!(server.diagnostics(&job.id).await, diagnostics);
    let r = server
        .http
        .get(server.url(&recording_url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.bytes().await.unwrap(), recording);
    let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{}/stream", job.id))).await;
    assert!(closed);
    assert_eq!(steps(&messages), (0..=before.step).collect::<Vec<_>>());
    assert_eq!(final_status(&messages), JobStatus::Succeeded);
    server.stop().await;
}

/// Rewrites a stored job's status as if the server had died while it was `status`.
fn pretend_unfinished(dir: &Path, status: JobStatus) {
    let path = dir.join("status.json");
    let mut info: JobInfo = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    info.status = status;
    info.finished = None;
    fs::write(&path, serde_json::to_vec(&info).unwrap()).unwrap();
}

#[tokio::test]
async fn jobs_left_queued_or_running_are_failed_interrupted() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let (a, b, c) = (
        server.submit(SMALL_CASE).await,
        server.submit(SMALL_CASE).await,
        server.submit(SMALL_CASE).await,
    );
    for job in [&a, &b, &c] {
        server.wait_finished(&job.id).await;
    }
    server.stop().await;

    let dir = |id: &str| data.path().join("jobs").join(id);
    // a: running without a recording; b: queued; c: running, and its recording complete but
    // not yet renamed (the crash came while closing the file).
    pretend_unfinished(&dir(&a.id), JobStatus::Running);
    fs::remove_file(dir(&a.id).join("recording.mcap")).unwrap();
    pretend_unfinished(&dir(&b.id), JobStatus::Queued);
    fs::remove_file(dir(&b.id).join("recording.mcap")).unwrap();
    pretend_unfinished(&dir(&c.id), JobStatus::Running);
    fs::rename(
        dir(&c.id).join("recording.mcap"),
        dir(&c.id).join("recording.mcap.partial"),
    )
    .unwrap();

    let server = Server::start(config(data.path())).await;
    for job in [&a, &b] {
        let after = server.job(&job.id).await;
        assert_eq!(after.status, JobStatus::Failed);
        assert_eq!(after.error.as_deref(), Some("interrupted"));
        assert!(after.finished.is_some());
        let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{}/stream", job.id))).await;
        assert!(closed);
        assert_eq!(final_status(&messages), JobStatus::Failed);
    }
    let after = server.job(&c.id).await;
    assert_eq!(
        after.status,
        JobStatus::Succeeded,
        "the recording's terminal status stands"
    );
    assert!(dir(&c.id).join("recording.mcap").exists());
    server.stop().await;

    // The interruption was written down: a second restart agrees.
    let server = Server::start(config(data.path())).await;
    assert_eq!(
        server.job(&a.id).await.error.as_deref(),
        Some("interrupted")
    );
    server.stop().await;
}

/// Runs the real `sphd` binary; returns it and its address (read from its log).
fn spawn_sphd(data: &Path) -> (Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sphd"))
        .args(["--bind", "127.0.0.1:0", "--threads", "1", "--data"])
        .arg(data)
        .env("RUST_LOG", "info")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let address = loop {
        let line = lines.next().expect("sphd logs its address").unwrap();
        if let Some(rest) = line.split("address=").nth(1) {
            break rest.split_whitespace().next().unwrap().to_string();
        }
    };
    // Keep draining its log so that it never blocks on a full pipe.
    std::thread::spawn(move || lines.for_each(drop));
    (child, address)
}

#[tokio::test]
async fn a_killed_server_recovers_the_recording_of_its_running_job() {
    let data = tempfile::tempdir().unwrap();
    let (mut sphd, address) = spawn_sphd(data.path());
    let http = reqwest::Client::new();
    let r = http
        .post(format!("http://{address}/v1/jobs"))
        .body(common::case_until(1000.0))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let job: JobInfo = r.json().await.unwrap();
    // Wait until the recorder has written a few chunks (each holds about 1300 steps here).
    let url = format!("http://{address}/v1/jobs/{}", job.id);
    for _ in 0..6000 {
        let info: JobInfo = http.get(&url).send().await.unwrap().json().await.unwrap();
        if info.step >= 10_000 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let partial = data
        .path()
        .join("jobs")
        .join(&job.id)
        .join("recording.mcap.partial");
    assert!(partial.exists());
    sphd.kill().unwrap(); // SIGKILL
    sphd.wait().unwrap();

    let server = Server::start(config(data.path())).await;
    let after = server.job(&job.id).await;
    assert_eq!(after.status, JobStatus::Failed);
    assert_eq!(after.error.as_deref(), Some("interrupted"));
    let r = server
        .http
        .get(server.url(&format!("/v1/jobs/{}/recording", job.id)))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let (messages, closed) =
        watch(&server.ws(&format!("/v1/jobs/{}/replay?speed=0", job.id))).await;
    assert!(closed);
    let StreamMessage::Status(end) = messages.last().unwrap() else {
        panic!("the replay ends with {:?}", messages.last());
    };
    assert_eq!(
        (end.status, end.error.as_deref()),
        (JobStatus::Failed, Some("interrupted"))
    );
    let recovered = steps(&messages);
    assert!(
        recovered.len() > 1000,
        "{} steps recovered",
        recovered.len()
    );
    assert_eq!(recovered, (0..recovered.len() as u64).collect::<Vec<_>>());
    assert_eq!(steps(&server.diagnostics(&job.id).await), recovered);
    assert_eq!(
        after.step,
        *recovered.last().unwrap(),
        "the job shows the last recorded step"
    );
    server.stop().await;
}
