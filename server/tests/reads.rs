//! Reading stored recordings: streamed in bounded memory, a bounded number at once, and never
//! a 5xx whatever the file holds (null energies of an older run, a cut or corrupt file, a file
//! deleted behind the server's back). Late watchers of a running job catch up from its
//! `.partial` recording and the hub's bounded tail.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::{config, refined_case, steps, watch, Server};
use futures_util::StreamExt;
use reqwest::StatusCode;
use sph_proto::{DiagnosticsRecord, JobInfo, JobStatus, StatusRecord, StreamMessage, Vec3};
use sph_runner::recorder::Recorder;
use tokio_tungstenite::tungstenite::protocol::frame::coding::CloseCode;
use tokio_tungstenite::tungstenite::Message;

fn record(step: u64) -> DiagnosticsRecord {
    DiagnosticsRecord {
        step,
        t: step as f64 * 1e-3,
        dt: 1e-3,
        kinetic_energy: 0.5,
        internal_energy: 2.0,
        potential_energy: 0.0,
        total_energy: 2.5,
        momentum: Vec3::default(),
        angular_momentum: Vec3::default(),
        mass: 1.0,
        mean_neighbours: 6.0,
        max_neighbours: 7,
    }
}

fn status(status: JobStatus, step: u64) -> StatusRecord {
    StatusRecord {
        status,
        step,
        t: step as f64 * 1e-3,
        error: None,
    }
}

/// A finished job of `steps + 1` diagnostics written straight into `data` (as a server that ran
/// it would have left it); `nan_from`: the energies of every step from there on are NaN, which
/// the recorder writes as `null`. Returns the job's id.
fn stored_job(data: &Path, steps: u64, nan_from: Option<u64>) -> String {
    let id = sph_server::ids::new_id();
    let dir = data.join("jobs").join(&id);
    let mut recorder = Recorder::create(&dir.join("recording.mcap"), common::SMALL_CASE).unwrap();
    recorder.status(&status(JobStatus::Running, 0)).unwrap();
    for step in 0..=steps {
        let mut d = record(step);
        if nan_from.is_some_and(|from| step >= from) {
            d.kinetic_energy = f64::NAN;
            d.total_energy = f64::NAN;
        }
        recorder.diagnostics(&d).unwrap();
    }
    recorder
        .status(&status(JobStatus::Succeeded, steps))
        .unwrap();
    recorder.finish().unwrap();
    let info = JobInfo {
        id: id.clone(),
        name: "stored".into(),
        status: JobStatus::Succeeded,
        step: steps,
        t: steps as f64 * 1e-3,
        t_end: steps as f64 * 1e-3,
        particles: 1,
        created: "2026-01-01T00:00:00Z".into(),
        started: Some("2026-01-01T00:00:01Z".into()),
        finished: Some("2026-01-01T00:00:02Z".into()),
        error: None,
        resumed: Vec::new(),
        checkpoint: None,
    };
    std::fs::write(dir.join("status.json"), serde_json::to_vec(&info).unwrap()).unwrap();
    id
}

/// `(opcode, start, length)` of an MCAP file's top-level records.
fn top_level_records(bytes: &[u8]) -> impl Iterator<Item = (u8, usize, usize)> + '_ {
    let mut at = 8;
    std::iter::from_fn(move || {
        let head = bytes.get(at..at + 9)?;
        let len = u64::from_le_bytes(head[1..].try_into().unwrap()) as usize;
        let record = (head[0], at, len);
        at += 9 + len;
        Some(record)
    })
}

fn recording(data: &Path, id: &str) -> std::path::PathBuf {
    data.join("jobs").join(id).join("recording.mcap")
}

/// Every text frame as JSON (so `null`s parse) and the close code, if any.
async fn watch_raw(url: &str) -> (Vec<serde_json::Value>, Option<CloseCode>) {
    let (mut ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    let mut messages = Vec::new();
    while let Some(m) = ws.next().await {
        match m.unwrap() {
            Message::Text(text) => messages.push(serde_json::from_str(text.as_str()).unwrap()),
            Message::Close(frame) => return (messages, frame.map(|f| f.code)),
            _ => {}
        }
    }
    (messages, None)
}

fn raw_steps(messages: &[serde_json::Value]) -> Vec<u64> {
    messages
        .iter()
        .filter(|m| m["type"] == "diagnostics")
        .map(|m| m["step"].as_u64().unwrap())
        .collect()
}

/// The body of a `/diagnostics` answer read as far as it goes: its lines and whether it ended
/// with an error (a transfer cut short) rather than normally.
async fn diagnostics_body(server: &Server, id: &str) -> (Vec<serde_json::Value>, bool) {
    let r = server.get(&format!("/v1/jobs/{id}/diagnostics")).await;
    assert_eq!(r.status(), StatusCode::OK);
    let mut r = r;
    let mut body = Vec::new();
    let failed = loop {
        match r.chunk().await {
            Ok(Some(bytes)) => body.extend_from_slice(&bytes),
            Ok(None) => break false,
            Err(_) => break true,
        }
    };
    let text = String::from_utf8(body).unwrap();
    let complete_lines = text.rsplit_once('\n').map_or("", |(lines, _)| lines);
    let lines = complete_lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (lines, failed)
}

async fn problem(r: reqwest::Response, status: StatusCode, says: &str) {
    assert_eq!(r.status(), status);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let body: serde_json::Value = r.json().await.unwrap();
    let detail = body["detail"].as_str().unwrap();
    assert!(detail.contains(says), "{detail:?} does not say {says:?}");
}

#[tokio::test]
async fn null_energies_are_served_as_recorded() {
    let data = tempfile::tempdir().unwrap();
    let id = stored_job(data.path(), 100, Some(60));
    let server = Server::start(config(data.path())).await;

    let (lines, failed) = diagnostics_body(&server, &id).await;
    assert!(!failed);
    assert_eq!(raw_steps(&lines), (0..=100).collect::<Vec<_>>());
    assert_eq!(lines[59]["kinetic_energy"], 0.5);
    assert!(lines[60]["kinetic_energy"].is_null() && lines[100]["total_energy"].is_null());
    assert_eq!(lines[100]["internal_energy"], 2.0);

    for path in ["stream", "replay?speed=0"] {
        let (messages, code) = watch_raw(&server.ws(&format!("/v1/jobs/{id}/{path}"))).await;
        assert_eq!(code, Some(CloseCode::Normal), "{path}");
        assert_eq!(
            raw_steps(&messages),
            (0..=100).collect::<Vec<_>>(),
            "{path}"
        );
        assert!(messages[61]["kinetic_energy"].is_null(), "{path}");
        assert_eq!(messages.last().unwrap()["status"], "succeeded", "{path}");
    }
    server.stop().await;
}

#[tokio::test]
async fn a_cut_or_corrupt_recording_is_served_up_to_where_it_breaks() {
    let data = tempfile::tempdir().unwrap();
    // About 9 MB of diagnostics: nine chunks.
    let cut = stored_job(data.path(), 20_000, None);
    let file = recording(data.path(), &cut);
    let len = std::fs::metadata(&file).unwrap().len();
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..len as usize / 2]).unwrap();
    // A byte flipped in the middle of the fifth chunk.
    let flipped = stored_job(data.path(), 20_000, None);
    let file = recording(data.path(), &flipped);
    let mut bytes = std::fs::read(&file).unwrap();
    let (start, len) = top_level_records(&bytes)
        .filter(|&(opcode, _, _)| opcode == 0x06)
        .map(|(_, start, len)| (start, len))
        .nth(4)
        .unwrap();
    bytes[start + 9 + len / 2] ^= 0xff;
    std::fs::write(&file, &bytes).unwrap();
    // Not an MCAP file at all.
    let garbage = stored_job(data.path(), 10, None);
    std::fs::write(recording(data.path(), &garbage), b"not a recording").unwrap();
    let server = Server::start(config(data.path())).await;

    for id in [&cut, &flipped] {
        let (lines, failed) = diagnostics_body(&server, id).await;
        assert!(
            failed,
            "the body of a broken recording does not end as if complete"
        );
        let got = raw_steps(&lines);
        assert!(
            got.len() > 1000,
            "what is readable is served: {} steps",
            got.len()
        );
        assert_eq!(got, (0..got.len() as u64).collect::<Vec<_>>());

        for path in ["stream", "replay?speed=0"] {
            let (messages, code) = watch_raw(&server.ws(&format!("/v1/jobs/{id}/{path}"))).await;
            assert_eq!(code, Some(CloseCode::Error), "{path}: closed with 1011");
            let streamed = raw_steps(&messages);
            assert!(streamed.len() > 1000, "{path}");
            assert_eq!(streamed, (0..streamed.len() as u64).collect::<Vec<_>>());
            let last = messages.last().unwrap();
            assert_eq!(
                (last["type"].as_str(), last["status"].as_str()),
                (Some("status"), Some("succeeded")),
                "{path}: ends with the job's terminal status"
            );
        }
    }

    let url = |path: &str| server.url(&format!("/v1/jobs/{garbage}/{path}"));
    let r = server.http.get(url("diagnostics")).send().await.unwrap();
    problem(r, StatusCode::CONFLICT, "unreadable").await;
    let (messages, code) = watch_raw(&server.ws(&format!("/v1/jobs/{garbage}/stream"))).await;
    assert_eq!(code, Some(CloseCode::Error));
    assert_eq!(messages.len(), 1);
    assert_eq!(messages[0]["status"], "succeeded");
    let r = server
        .http
        .get(url("replay"))
        .header("connection", "upgrade")
        .header("upgrade", "websocket")
        .header("sec-websocket-version", "13")
        .header("sec-websocket-key", "dGhlIHNhbXBsZSBub25jZQ==")
        .send()
        .await
        .unwrap();
    problem(r, StatusCode::CONFLICT, "unreadable").await;
    server.stop().await;
}

#[tokio::test]
async fn a_recording_deleted_behind_the_servers_back_is_a_404() {
    let data = tempfile::tempdir().unwrap();
    let id = stored_job(data.path(), 10, None);
    let server = Server::start(config(data.path())).await;
    std::fs::remove_file(recording(data.path(), &id)).unwrap();
    let r = server.get(&format!("/v1/jobs/{id}/diagnostics")).await;
    problem(r, StatusCode::NOT_FOUND, "recording.mcap is missing").await;
    // The stream of the finished job still ends with its status.
    let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{id}/stream"))).await;
    assert!(closed);
    assert_eq!(common::final_status(&messages), JobStatus::Succeeded);
    server.stop().await;
}

#[tokio::test]
async fn heavy_reads_beyond_the_limit_get_503_with_retry_after() {
    let data = tempfile::tempdir().unwrap();
    // About 45 MB of NDJSON: far more than the channel and the sockets buffer.
    let id = stored_job(data.path(), 100_000, None);
    let mut cfg = config(data.path());
    cfg.max_heavy_reads = 1;
    let server = Server::start(cfg).await;
    let url = server.url(&format!("/v1/jobs/{id}/diagnostics"));

    // A client that takes the answer's head and reads none of its body holds the one slot.
    let stalled = server.http.get(&url).send().await.unwrap();
    assert_eq!(stalled.status(), StatusCode::OK);
    let r = server.http.get(&url).send().await.unwrap();
    assert_eq!(r.headers()["retry-after"], "2");
    problem(r, StatusCode::SERVICE_UNAVAILABLE, "--max-heavy-reads").await;
    let r = server
        .http
        .get(server.url(&format!("/v1/jobs/{id}/replay")))
        .header("connection", "upgrade")
        .header("upgrade", "websocket")
        .header("sec-websocket-version", "13")
        .header("sec-websocket-key", "dGhlIHNhbXBsZSBub25jZQ==")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::SERVICE_UNAVAILABLE);

    // The slot is free again once that client has gone.
    drop(stalled);
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let r = server.http.get(&url).send().await.unwrap();
        if r.status() == StatusCode::OK {
            let text = r.text().await.unwrap();
            assert_eq!(text.lines().count(), 100_001);
            break;
        }
        assert!(Instant::now() < deadline, "the slot was never released");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    server.stop().await;
}

#[tokio::test]
async fn late_watchers_catch_up_from_the_partial_recording_and_the_tail() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    // The hub keeps the latest 32 messages: a watcher joining at step 300 reads the first
    // steps from the `.partial` file (which the recorder flushes every 2 s).
    cfg.stream_tail = 32;
    let server = Server::start(cfg).await;
    // 1600 particles, about 4000 steps.
    let job = server.submit(&refined_case(8, 0.6)).await;
    let url = server.ws(&format!("/v1/jobs/{}/stream", job.id));
    let early = tokio::spawn({
        let url = url.clone();
        async move { watch(&url).await }
    });
    let joined = server.wait_until(&job.id, |j| j.step >= 300).await;
    let late = tokio::spawn({
        let url = url.clone();
        async move { watch(&url).await }
    });
    let so_far = server.diagnostics(&job.id).await;
    let (late, late_closed) = late.await.unwrap();
    let (early, early_closed) = early.await.unwrap();
    let done = server.wait_finished(&job.id).await;

    assert_eq!(joined.status, JobStatus::Running);
    assert_eq!(done.status, JobStatus::Succeeded);
    assert!(early_closed && late_closed);
    let all: Vec<u64> = (0..=done.step).collect();
    assert_eq!(steps(&early), all);
    assert_eq!(late, early, "the late watcher received the same messages");
    let StreamMessage::Status(first) = &late[0] else {
        panic!("the stream starts with {:?}", late[0]);
    };
    assert_eq!(first.status, JobStatus::Queued);
    // `/diagnostics` of the running job: every step so far, once, in order.
    let got = steps(&so_far);
    assert!(got.len() > 300, "{} steps", got.len());
    assert_eq!(got, (0..got.len() as u64).collect::<Vec<_>>());
    assert_eq!(&so_far[..], &late[2..2 + got.len()]);
    server.stop().await;
}

#[tokio::test]
async fn a_late_watcher_of_a_long_job_goes_on_live_after_catching_up() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    // About 60 000 steps; the watcher joins after 10 000, when the hub keeps only the latest
    // 4096, and catches up from the recording while the job runs on.
    let job = server.submit(&common::case_until(70.0)).await;
    let joined = server.wait_until(&job.id, |j| j.step >= 10_000).await;
    let (messages, closed) = watch(&server.ws(&format!("/v1/jobs/{}/stream", job.id))).await;
    let done = server.wait_finished(&job.id).await;
    assert_eq!(joined.status, JobStatus::Running);
    assert!(closed);
    assert!(
        !messages
            .iter()
            .any(|m| matches!(m, StreamMessage::Lagged { .. })),
        "the catch-up lost nothing"
    );
    assert_eq!(steps(&messages), (0..=done.step).collect::<Vec<_>>());
    assert_eq!(common::final_status(&messages), JobStatus::Succeeded);
    server.stop().await;
}

#[tokio::test]
async fn a_client_that_stops_reading_gives_its_slot_back_and_its_body_is_cut() {
    let data = tempfile::tempdir().unwrap();
    let id = stored_job(data.path(), 100_000, None);
    let mut cfg = config(data.path());
    cfg.max_heavy_reads = 1;
    let server = Server::start(cfg).await;
    let url = server.url(&format!("/v1/jobs/{id}/diagnostics"));
    let mut stalled = server.http.get(&url).send().await.unwrap();
    assert_eq!(stalled.status(), StatusCode::OK);
    // The stalled client never reads, and never goes away: its reader gives up after 30 s.
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let r = server.http.get(&url).send().await.unwrap();
        if r.status() == StatusCode::OK {
            assert_eq!(r.text().await.unwrap().lines().count(), 100_001);
            break;
        }
        assert_eq!(r.status(), StatusCode::SERVICE_UNAVAILABLE);
        assert!(Instant::now() < deadline, "the stalled read kept its slot");
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    let mut body = Vec::new();
    let failed = loop {
        match stalled.chunk().await {
            Ok(Some(bytes)) => body.extend_from_slice(&bytes),
            Ok(None) => break false,
            Err(_) => break true,
        }
    };
    assert!(failed, "the given-up body does not end as if complete");
    assert!(body.iter().filter(|&&b| b == b'\n').count() < 100_001);
    server.stop().await;
}
