//! Jobs survive a restart of the server: a stopped server suspends its running job at a
//! checkpoint and resumes it first; a job interrupted without a checkpoint it can resume from is
//! failed "interrupted" and its partial recording recovered (server/tests/resume.rs: resuming
//! after a crash).

mod common;

use std::fs;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{config, final_status, spawn_sphd, spawn_sphd_with, steps, watch, Server, SMALL_CASE};
use reqwest::StatusCode;
use sph_proto::{JobInfo, JobStatus, StreamMessage};

#[tokio::test]
async fn jobs_survive_a_restart() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    let before = server.wait_finished(&job.id).await;
    let diagnostics = server.diagnostics(&job.id).await;
    let recording_url = format!("/v1/jobs/{}/recording", job.id);
    let recording = server.get(&recording_url).await;
    let recording = recording.bytes().await.unwrap();
    server.stop().await;

    let server = Server::start(config(data.path())).await;
    let list = server.list().await;
    assert_eq!(list.jobs, std::slice::from_ref(&before));
    assert_eq!(server.job(&job.id).await, before);
    assert_eq!(server.diagnostics(&job.id).await, diagnostics);
    let r = server.get(&recording_url).await;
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
async fn jobs_left_running_are_failed_interrupted_and_queued_ones_run() {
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
    let after = server.job(&a.id).await;
    assert_eq!(after.status, JobStatus::Failed);
    // It left checkpoints, but no recording to continue.
    assert_eq!(
        after.error.as_deref(),
        Some("interrupted: its recording is missing")
    );
    assert!(after.finished.is_some());
    let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{}/stream", a.id))).await;
    assert!(closed);
    assert_eq!(final_status(&messages), JobStatus::Failed);
    // The queued job was queued again and runs, streamed from its queued status.
    let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{}/stream", b.id))).await;
    assert!(closed);
    assert_eq!(final_status(&messages), JobStatus::Succeeded);
    assert_eq!(
        server.wait_finished(&b.id).await.status,
        JobStatus::Succeeded
    );
    assert!(dir(&b.id).join("recording.mcap").exists());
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
        Some("interrupted: its recording is missing")
    );
    server.stop().await;
}

/// An RFC 3339 UTC time as (date, seconds of the day), which orders correctly (the fraction
/// of a second has as many digits as it needs, so the strings do not).
fn instant(rfc3339: &str) -> (String, f64) {
    let (date, time) = rfc3339.trim_end_matches('Z').split_once('T').unwrap();
    let parts: Vec<f64> = time.split(':').map(|p| p.parse().unwrap()).collect();
    (
        date.to_string(),
        parts[0] * 3600.0 + parts[1] * 60.0 + parts[2],
    )
}

fn started_at(info: &JobInfo) -> (String, f64) {
    instant(info.started.as_deref().expect("started"))
}

fn finished_at(info: &JobInfo) -> (String, f64) {
    instant(info.finished.as_deref().expect("finished"))
}

#[tokio::test]
async fn a_stopped_server_suspends_its_running_job_and_requeues_the_waiting_ones_in_order() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let running = server.submit(&common::case_until(1000.0)).await;
    let waiting = [
        server.submit(SMALL_CASE).await,
        server.submit(SMALL_CASE).await,
        server.submit(SMALL_CASE).await,
    ];
    server
        .wait_until(&running.id, |j| {
            j.status == JobStatus::Running && j.step > 50
        })
        .await;
    server.stop().await;

    // The running job is suspended at a checkpoint, its recording left to be continued.
    let dir = data.path().join("jobs").join(&running.id);
    let stored: JobInfo =
        serde_json::from_slice(&fs::read(dir.join("status.json")).unwrap()).unwrap();
    assert_eq!(stored.status, JobStatus::Running);
    assert_eq!(stored.checkpoint.map(|c| c.step), Some(stored.step));
    assert!(dir.join("recording.mcap.partial").exists());
    for job in &waiting {
        let path = data.path().join("jobs").join(&job.id).join("status.json");
        let stored: JobInfo = serde_json::from_slice(&fs::read(path).unwrap()).unwrap();
        assert_eq!(stored.status, JobStatus::Queued, "{stored:?}");
    }

    // It resumes first, from that checkpoint; cancelled, it frees the slot for the others.
    let server = Server::start(config(data.path())).await;
    let resumed = server.job(&running.id).await;
    assert_eq!(resumed.status, JobStatus::Running);
    assert_eq!(resumed.resumed.len(), 1);
    assert_eq!(resumed.resumed[0].from_step, stored.step);
    assert_eq!(
        server.cancel(&running.id).await.status(),
        StatusCode::ACCEPTED
    );
    let mut done = Vec::new();
    for job in &waiting {
        let info = server.wait_finished(&job.id).await;
        assert_eq!(info.status, JobStatus::Succeeded, "{info:?}");
        done.push(info);
    }
    // One slot: each started after the one before it had finished, in submission order.
    for pair in done.windows(2) {
        assert!(started_at(&pair[1]) >= finished_at(&pair[0]), "{pair:?}");
    }
    let after = server.job(&running.id).await;
    assert_eq!(after, stored_after_restart(&data, &running.id));
    server.stop().await;
}

fn stored_after_restart(data: &tempfile::TempDir, id: &str) -> JobInfo {
    let path = data.path().join("jobs").join(id).join("status.json");
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

#[tokio::test]
async fn jobs_whose_status_is_broken_are_listed_failed_and_can_be_deleted() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let (torn, missing) = (
        server.submit(SMALL_CASE).await,
        server.submit(SMALL_CASE).await,
    );
    for job in [&torn, &missing] {
        server.wait_finished(&job.id).await;
    }
    server.stop().await;
    let dir = |id: &str| data.path().join("jobs").join(id);
    fs::write(dir(&torn.id).join("status.json"), b"{\"id\": ").unwrap();
    fs::remove_file(dir(&missing.id).join("status.json")).unwrap();

    let server = Server::start(config(data.path())).await;
    let list = server.list().await;
    assert_eq!(list.jobs.len(), 2, "{list:?}");
    for job in [&torn, &missing] {
        let info = server.job(&job.id).await;
        assert_eq!(info.status, JobStatus::Failed);
        assert_eq!(info.name, "small_1d", "named from its case.json");
        let why = info.error.unwrap();
        assert!(why.contains("status could not be read"), "{why}");
        let r = server
            .http
            .delete(server.url(&format!("/v1/jobs/{}", job.id)))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::NO_CONTENT);
        assert!(!dir(&job.id).exists());
    }
    server.stop().await;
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
    let r = server.get(&format!("/v1/jobs/{}/recording", job.id)).await;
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

#[tokio::test]
async fn sigterm_suspends_the_running_job_within_the_grace_period_and_keeps_the_queue() {
    let grace = Duration::from_secs(30);
    let data = tempfile::tempdir().unwrap();
    let (mut sphd, address) = spawn_sphd_with(
        data.path(),
        &["--shutdown-grace-seconds", &grace.as_secs().to_string()],
    );
    let http = reqwest::Client::new();
    let submit = |case: String| {
        let http = http.clone();
        let url = format!("http://{address}/v1/jobs");
        async move {
            let r = http.post(url).body(case).send().await.unwrap();
            assert_eq!(r.status(), StatusCode::ACCEPTED);
            r.json::<JobInfo>().await.unwrap()
        }
    };
    let running = submit(common::case_until(1000.0)).await;
    let queued = submit(SMALL_CASE.to_string()).await;
    let url = format!("http://{address}/v1/jobs/{}", running.id);
    for _ in 0..6000 {
        let info: JobInfo = http.get(&url).send().await.unwrap().json().await.unwrap();
        if info.step >= 2000 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // A watcher of the running job hears its end before sphd exits.
    let url = format!("ws://{address}/v1/jobs/{}/stream?every=1000", running.id);
    let (ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    let watcher = tokio::spawn(common::read_socket(ws));
    let term = Command::new("kill")
        .args(["-TERM", &sphd.id().to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    let sent = Instant::now();
    let exit = loop {
        if let Some(exit) = sphd.try_wait().unwrap() {
            break exit;
        }
        if sent.elapsed() > 2 * grace {
            let _ = sphd.kill();
            panic!("sphd still runs {:?} after SIGTERM", sent.elapsed());
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let took = sent.elapsed();
    assert!(exit.success(), "{exit:?}");
    assert!(took < grace, "sphd took {took:?} to stop");

    let dir = data.path().join("jobs").join(&running.id);
    let stored: JobInfo =
        serde_json::from_slice(&fs::read(dir.join("status.json")).unwrap()).unwrap();
    // Suspended at a checkpoint of its last step, the recording synced up to it.
    assert_eq!(stored.status, JobStatus::Running);
    assert_eq!(stored.checkpoint.map(|c| c.step), Some(stored.step));
    let partial = dir.join("recording.mcap.partial");
    let mut recorded = Vec::new();
    sph_runner::recording::for_each_message_lenient(&partial, |_, m| {
        if let sph_runner::recording::Message::Diagnostics(d) = m {
            recorded.push(d.step);
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(recorded.len() > 2000, "{} steps recorded", recorded.len());
    assert_eq!(recorded, (0..=stored.step).collect::<Vec<_>>());
    // The watcher's stream ends without a terminal status: it reconnects to the resumed job.
    let (messages, _) = watcher.await.unwrap();
    assert!(
        !messages
            .iter()
            .any(|m| matches!(m, StreamMessage::Status(s) if s.status.is_terminal())),
        "{:?}",
        messages.last()
    );
    let waiting = data
        .path()
        .join("jobs")
        .join(&queued.id)
        .join("status.json");
    let waiting: JobInfo = serde_json::from_slice(&fs::read(waiting).unwrap()).unwrap();
    assert_eq!(waiting.status, JobStatus::Queued);

    // The suspended job resumes first, from its checkpoint; cancelled, it frees the slot.
    let server = Server::start(config(data.path())).await;
    let resumed = server.job(&running.id).await;
    assert_eq!(resumed.status, JobStatus::Running);
    assert_eq!(
        resumed.resumed.first().map(|r| r.from_step),
        Some(stored.step)
    );
    assert_eq!(
        server.cancel(&running.id).await.status(),
        StatusCode::ACCEPTED
    );
    assert_eq!(
        server.wait_finished(&queued.id).await.status,
        JobStatus::Succeeded
    );
    server.stop().await;
}
