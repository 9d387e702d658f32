//! Jobs survive crashes: a dam break whose sphd is killed (SIGKILL) at five random points, and
//! whose newest checkpoint is damaged once, finishes with a recording equal, message for
//! message, to that of a run never interrupted (every step's diagnostics once, in order, every
//! frame); a server stopped gracefully suspends its job at a checkpoint and resumes it.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::{assert_same_recording, spawn_sphd_with, uninterrupted, Server};
use reqwest::StatusCode;
use sph_proto::{JobInfo, JobStatus};
use sph_runner::recording::{self, Recording};

/// The 2D dam break preset, with a checkpoint every 0.02 s of simulation time.
fn dam_break() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/dam_break_2d.json");
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    case["output"]["checkpoint_interval"] = serde_json::json!(0.02);
    case.to_string()
}

/// A small deterministic generator (the seed is printed, so a failure can be replayed).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

async fn info(http: &reqwest::Client, address: &str, id: &str) -> Option<JobInfo> {
    let r = http
        .get(format!("http://{address}/v1/jobs/{id}"))
        .send()
        .await
        .ok()?;
    r.json().await.ok()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn five_kills_and_a_damaged_checkpoint_lose_nothing() {
    let case = dam_break();
    let data = tempfile::tempdir().unwrap();
    let want = uninterrupted(&case, data.path());
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos() as u64;
    println!("seed {seed}");
    let mut rng = Lcg(seed);
    let http = reqwest::Client::new();
    let flags = ["--checkpoint-every", "1"];
    let (mut sphd, mut address) = spawn_sphd_with(data.path(), &flags);
    let r = http
        .post(format!("http://{address}/v1/jobs"))
        .body(case.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let id = r.json::<JobInfo>().await.unwrap().id;
    let checkpoints = data.path().join("jobs").join(&id).join("checkpoints");
    let total = want.diagnostics.len() as u64 - 1;
    let mut kills = Vec::new();
    for kill in 0..5u64 {
        // Somewhere in the next fifth of the run, past a checkpoint written by this server.
        let target = total * kill / 6 + (rng.unit() * (total / 6) as f64) as u64 + 120;
        let deadline = Instant::now() + Duration::from_secs(120);
        loop {
            let i = info(&http, &address, &id).await;
            if i.as_ref()
                .is_some_and(|i| i.step >= target && i.checkpoint.is_some())
            {
                break;
            }
            assert!(
                i.is_none_or(|i| !i.status.is_terminal()),
                "the job ended before kill {kill}"
            );
            assert!(Instant::now() < deadline, "no progress to step {target}");
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        sphd.kill().unwrap(); // SIGKILL
        sphd.wait().unwrap();
        kills.push(target);
        // The newest checkpoint on disk at the kill: the server may have written one past
        // `target` between the poll and the kill.
        let newest_step = std::fs::read_dir(&checkpoints)
            .unwrap()
            .filter_map(|e| {
                let name = e.unwrap().file_name().into_string().ok()?;
                let stem = name.strip_suffix(".sphc")?;
                stem.rsplit('-').next()?.parse::<u64>().ok()
            })
            .max()
            .unwrap();
        if kill == 2 {
            // The newest checkpoint is damaged: the job resumes from the one before it.
            let mut files: Vec<_> = std::fs::read_dir(&checkpoints)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "sphc"))
                .collect();
            files.sort_by_key(|p| std::fs::metadata(p).unwrap().modified().unwrap());
            let newest = files.last().unwrap();
            let mut bytes = std::fs::read(newest).unwrap();
            let at = bytes.len() / 2;
            bytes[at] ^= 0xff;
            std::fs::write(newest, bytes).unwrap();
        }
        (sphd, address) = spawn_sphd_with(data.path(), &flags);
        let i = info(&http, &address, &id).await.unwrap();
        assert_eq!(i.resumed.len() as u64, kill + 1, "{i:?}");
        assert!(
            i.resumed[kill as usize].from_step <= newest_step,
            "resumed from step {} past the newest checkpoint {newest_step}",
            i.resumed[kill as usize].from_step
        );
    }
    println!("killed at steps {kills:?}");
    let deadline = Instant::now() + Duration::from_secs(180);
    let done = loop {
        let i = info(&http, &address, &id).await.unwrap();
        if i.status.is_terminal() {
            break i;
        }
        assert!(Instant::now() < deadline, "the job did not finish: {i:?}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert_eq!(done.status, JobStatus::Succeeded, "{done:?}");
    assert_eq!(done.resumed.len(), 5);
    sphd.kill().unwrap();
    sphd.wait().unwrap();
    let got = recording::read(&data.path().join("jobs").join(&id).join("recording.mcap")).unwrap();
    assert_same_recording(&got, &want);
}

#[tokio::test]
async fn a_stopped_server_suspends_its_job_at_a_checkpoint_and_resumes_it() {
    suspended_and_resumed(dam_break()).await;
}

#[tokio::test]
async fn a_job_with_moving_walls_resumes_to_the_same_recording_and_walls() {
    // The piston at twice its spacing to 0.6 s (about 1,500 steps), a checkpoint every 0.02 s.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cases/piston_wave_maker_2d.json"
    );
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for b in case["particles"].as_array_mut().unwrap() {
        b["spacing"] = serde_json::json!(0.02);
    }
    case["time"]["end"] = serde_json::json!(0.6);
    case["output"]["checkpoint_interval"] = serde_json::json!(0.02);
    suspended_and_resumed(case.to_string()).await;
}

/// `case` stopped by a server's shutdown after step 300 and resumed by the next server: the
/// recording (diagnostics, frames, the walls) is that of the uninterrupted run.
async fn suspended_and_resumed(case: String) {
    let data = tempfile::tempdir().unwrap();
    let want = uninterrupted(&case, data.path());
    let server = Server::start(common::config(data.path())).await;
    let job = server.submit(&case).await;
    server
        .wait_until(&job.id, |j| j.status == JobStatus::Running && j.step > 300)
        .await;
    server.stop().await;
    let stored: JobInfo = serde_json::from_slice(
        &std::fs::read(data.path().join("jobs").join(&job.id).join("status.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(stored.status, JobStatus::Running, "{stored:?}");
    let checkpoint = stored.checkpoint.expect("a checkpoint at the stop");
    assert_eq!(checkpoint.step, stored.step, "suspended at its checkpoint");

    let server = Server::start(common::config(data.path())).await;
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Succeeded);
    assert_eq!(done.resumed.len(), 1);
    assert_eq!(
        done.resumed[0].from_step, checkpoint.step,
        "nothing recomputed"
    );
    server.stop().await;
    let got = recording::read(
        &data
            .path()
            .join("jobs")
            .join(&job.id)
            .join("recording.mcap"),
    )
    .unwrap();
    assert_same_recording(&got, &want);
}

/// The dam break to `end`, with a frame every 0.02 s (so that its frames do not depend on the
/// end) and a checkpoint every 0.05 s.
fn dam_break_until(end: f64, extra: serde_json::Value) -> String {
    let mut case: serde_json::Value = serde_json::from_str(&dam_break()).unwrap();
    case["time"]["end"] = serde_json::json!(end);
    case["output"] = serde_json::json!({"frame_interval": 0.02, "checkpoint_interval": 0.05});
    if let serde_json::Value::Object(m) = extra {
        for (k, v) in m {
            case[k] = v;
        }
    }
    case.to_string()
}

fn recorded(data: &Path, id: &str) -> Recording {
    recording::read(&data.join("jobs").join(id).join("recording.mcap")).unwrap()
}

async fn post(server: &Server, path: &str, body: &str) -> reqwest::Response {
    reqwest::Client::new()
        .post(server.url(path))
        .body(body.to_string())
        .send()
        .await
        .unwrap()
}

#[tokio::test]
async fn a_run_continued_to_a_later_end_equals_the_longer_run() {
    let data = tempfile::tempdir().unwrap();
    let want = uninterrupted(&dam_break_until(0.4, serde_json::json!({})), data.path());
    let server = Server::start(common::config(data.path())).await;
    let job = server
        .submit(&dam_break_until(0.2, serde_json::json!({})))
        .await;
    assert_eq!(
        server.wait_finished(&job.id).await.status,
        JobStatus::Succeeded
    );
    // Bad continuations are refused, naming why.
    let r = post(
        &server,
        &format!("/v1/jobs/{}/continue", job.id),
        r#"{"end": 0.1}"#,
    )
    .await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    assert!(r.text().await.unwrap().contains("/end"));
    let r = post(
        &server,
        &format!("/v1/jobs/{}/continue", job.id),
        r#"{"stop": 1}"#,
    )
    .await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let r = post(
        &server,
        &format!("/v1/jobs/{}/continue", job.id),
        r#"{"end": 0.4}"#,
    )
    .await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Succeeded, "{done:?}");
    assert_eq!((done.t_end, done.resumed.len()), (0.4, 1));
    assert_eq!(done.resumed[0].why, "continue");
    server.stop().await;
    assert_same_recording(&recorded(data.path(), &job.id), &want);
}

#[tokio::test]
async fn a_branch_with_the_same_case_equals_its_source_and_one_with_other_physics_runs() {
    let data = tempfile::tempdir().unwrap();
    let case = dam_break_until(0.3, serde_json::json!({}));
    let server = Server::start(common::config(data.path())).await;
    let source = server.submit(&case).await;
    assert_eq!(
        server.wait_finished(&source.id).await.status,
        JobStatus::Succeeded
    );
    let from = serde_json::json!({"initial_state": {"job": source.id, "time": 0.1}});
    let branch = server.submit(&dam_break_until(0.3, from.clone())).await;
    assert_eq!(
        server.wait_finished(&branch.id).await.status,
        JobStatus::Succeeded
    );
    let (a, b) = (
        recorded(data.path(), &source.id),
        recorded(data.path(), &branch.id),
    );
    // The branch starts at the source's checkpoint nearest t = 0.1 and steps on as it did.
    let first = b.diagnostics[0];
    assert!((first.t - 0.1).abs() < 0.01, "starts at t = {}", first.t);
    let from_step = first.step as usize;
    assert_eq!(b.diagnostics.len(), a.diagnostics.len() - from_step);
    for (x, y) in a.diagnostics[from_step..].iter().zip(&b.diagnostics) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
    }
    assert_eq!(a.frames.last(), b.frames.last(), "the final frame");
    // Other physics from the same state: computed again, and it runs.
    let mut other: serde_json::Value = serde_json::from_str(&dam_break_until(0.15, from)).unwrap();
    other["physics"]["viscosity"] =
        serde_json::json!({"monaghan1992": {"alpha": 0.2, "beta": 0.0}});
    let other = server.submit(&other.to_string()).await;
    assert_eq!(
        server.wait_finished(&other.id).await.status,
        JobStatus::Succeeded
    );
    // Another particle set is refused, naming the field.
    let mut moved: serde_json::Value = serde_json::from_str(&dam_break_until(
        0.3,
        serde_json::json!({"initial_state": {"job": source.id, "time": 0.1}}),
    ))
    .unwrap();
    moved["particles"][0]["spacing"] = serde_json::json!(0.04);
    let r = post(&server, "/v1/jobs", &moved.to_string()).await;
    assert!(r.status().is_client_error(), "{}", r.status());
    assert!(r.text().await.unwrap().contains("/particles"));
    let unknown = dam_break_until(
        0.3,
        serde_json::json!({"initial_state": {"job": "01ARZ3NDEKTSV4RRFFQ69G5FAV", "time": 0.1}}),
    );
    let r = post(&server, "/v1/jobs", &unknown).await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    assert!(r.text().await.unwrap().contains("/initial_state/job"));
    server.stop().await;
}

#[tokio::test]
async fn a_paused_job_and_a_cancelled_one_continue_to_the_uninterrupted_result() {
    let data = tempfile::tempdir().unwrap();
    let case = dam_break_until(0.3, serde_json::json!({}));
    let want = uninterrupted(&case, data.path());
    let server = Server::start(common::config(data.path())).await;
    // A wall-clock budget of 0.3 s: paused with a checkpoint, then continued to its end.
    let mut budget: serde_json::Value = serde_json::from_str(&case).unwrap();
    budget["time"]["max_wall_seconds"] = serde_json::json!(0.3);
    let paused = server.submit(&budget.to_string()).await;
    let info = server.wait_finished(&paused.id).await;
    assert_eq!(info.status, JobStatus::Paused, "{info:?}");
    assert_eq!(info.checkpoint.map(|c| c.step), Some(info.step));
    let r = post(&server, &format!("/v1/jobs/{}/continue", paused.id), "").await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    // It pauses again at each budget; continued until it succeeds (bounded).
    let mut done = server.wait_finished(&paused.id).await;
    for _ in 0..50 {
        if done.status != JobStatus::Paused {
            break;
        }
        post(&server, &format!("/v1/jobs/{}/continue", paused.id), "").await;
        done = server.wait_finished(&paused.id).await;
    }
    assert_eq!(done.status, JobStatus::Succeeded, "{done:?}");
    assert_same_recording(&recorded(data.path(), &paused.id), &want);

    // Cancelled while running: its final checkpoint lets it continue to the same result.
    let cancelled = server.submit(&case).await;
    server
        .wait_until(&cancelled.id, |j| {
            j.status == JobStatus::Running && j.step > 200
        })
        .await;
    server.cancel(&cancelled.id).await;
    let info = server.wait_finished(&cancelled.id).await;
    assert_eq!(info.status, JobStatus::Cancelled);
    assert_eq!(
        info.checkpoint.map(|c| c.step),
        Some(info.step),
        "a final checkpoint"
    );
    let r = post(&server, &format!("/v1/jobs/{}/continue", cancelled.id), "").await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let done = server.wait_finished(&cancelled.id).await;
    assert_eq!(done.status, JobStatus::Succeeded, "{done:?}");
    server.stop().await;
    assert_same_recording(&recorded(data.path(), &cancelled.id), &want);
}

#[tokio::test]
async fn a_job_whose_checkpoints_are_all_damaged_fails_naming_why_and_keeps_its_recording() {
    let case = dam_break();
    let data = tempfile::tempdir().unwrap();
    let http = reqwest::Client::new();
    let (mut sphd, address) = spawn_sphd_with(data.path(), &["--checkpoint-every", "1"]);
    let r = http
        .post(format!("http://{address}/v1/jobs"))
        .body(case)
        .send()
        .await
        .unwrap();
    let id = r.json::<JobInfo>().await.unwrap().id;
    let deadline = Instant::now() + Duration::from_secs(120);
    let checkpoint = loop {
        let i = info(&http, &address, &id).await;
        if let Some(c) = i.and_then(|i| i.checkpoint.filter(|_| i.step > 400)) {
            break c;
        }
        assert!(Instant::now() < deadline, "no checkpoint");
        tokio::time::sleep(Duration::from_millis(5)).await;
    };
    sphd.kill().unwrap();
    sphd.wait().unwrap();
    let checkpoints = data.path().join("jobs").join(&id).join("checkpoints");
    for entry in std::fs::read_dir(&checkpoints).unwrap() {
        let path = entry.unwrap().path();
        let mut bytes = std::fs::read(&path).unwrap();
        let at = bytes.len() - 5;
        bytes[at] ^= 0x40;
        std::fs::write(&path, bytes).unwrap();
    }
    let server = Server::start(common::config(data.path())).await;
    let after = server.job(&id).await;
    assert_eq!(after.status, JobStatus::Failed);
    let error = after.error.unwrap();
    assert!(
        error.starts_with("interrupted: no checkpoint to resume from"),
        "{error}"
    );
    assert!(error.contains("checksum mismatch"), "{error}");
    let r = server.get(&format!("/v1/jobs/{id}/recording")).await;
    assert_eq!(r.status(), StatusCode::OK, "the recording is kept");
    let kept = recorded(data.path(), &id);
    // At least up to the newest checkpoint (the recording is synced before each).
    assert!(
        kept.diagnostics.len() as u64 > checkpoint.step,
        "{} steps kept, checkpoint at {}",
        kept.diagnostics.len(),
        checkpoint.step
    );
    server.stop().await;
}
