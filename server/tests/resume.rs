//! Jobs survive crashes: a dam break whose sphd is killed (SIGKILL) at five random points, and
//! whose newest checkpoint is damaged once, finishes with a recording equal, message for
//! message, to that of a run never interrupted (every step's diagnostics once, in order, every
//! frame); a server stopped gracefully suspends its job at a checkpoint and resumes it.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::{spawn_sphd_with, Server};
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

/// The same case run in-process without interruption nor checkpoints.
fn uninterrupted(case_json: &str, dir: &Path) -> Recording {
    let case = sph_proto::parse_case(case_json, &Default::default()).unwrap();
    let path = dir.join("reference.mcap");
    let outcome = sph_runner::run_job(
        sph_runner::JobSpec {
            case: &case,
            case_json,
            recording: Some(&path),
            stop_after_steps: None,
            start: sph_runner::Start::Fresh,
            checkpoints: None,
        },
        &mut sph_runner::Quiet,
    );
    assert_eq!(outcome.status.status, JobStatus::Succeeded);
    recording::read(&path).unwrap()
}

/// A small deterministic generator (the seed is printed, so a failure can be replayed).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

async fn info(http: &reqwest::Client, address: &str, id: &str) -> Option<JobInfo> {
    let r = http.get(format!("http://{address}/v1/jobs/{id}")).send().await.ok()?;
    r.json().await.ok()
}

fn assert_same_recording(got: &Recording, want: &Recording) {
    let steps: Vec<u64> = got.diagnostics.iter().map(|d| d.step).collect();
    assert_eq!(steps, (0..want.diagnostics.len() as u64).collect::<Vec<_>>(), "every step once, in order");
    for (a, b) in got.diagnostics.iter().zip(&want.diagnostics) {
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "step {}", b.step);
    }
    assert_eq!(got.frames.len(), want.frames.len(), "frames");
    for (a, b) in got.frames.iter().zip(&want.frames) {
        assert_eq!(a, b, "the frame of step {}", b.step);
    }
    assert_eq!(got.boundary, want.boundary);
    let statuses: Vec<_> = got.statuses.iter().map(|s| s.status).collect();
    assert_eq!(statuses, vec![JobStatus::Running, JobStatus::Succeeded]);
    assert_eq!(got.statuses, want.statuses);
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
            if i.as_ref().is_some_and(|i| i.step >= target && i.checkpoint.is_some()) {
                break;
            }
            assert!(i.is_none_or(|i| !i.status.is_terminal()), "the job ended before kill {kill}");
            assert!(Instant::now() < deadline, "no progress to step {target}");
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        sphd.kill().unwrap(); // SIGKILL
        sphd.wait().unwrap();
        kills.push(target);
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
        assert!(i.resumed[kill as usize].from_step <= target);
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
    let case = dam_break();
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
    assert_eq!(done.resumed[0].from_step, checkpoint.step, "nothing recomputed");
    server.stop().await;
    let got = recording::read(&data.path().join("jobs").join(&job.id).join("recording.mcap")).unwrap();
    assert_same_recording(&got, &want);
}
