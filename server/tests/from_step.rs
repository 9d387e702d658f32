//! `GET /v1/jobs/{id}/stream?from_step=K`: a watcher that resumes gets the steps from K on,
//! each once and in order, and every status; a bad K is a 400 naming `from_step`.

mod common;

use common::{config, final_status, refined_case, steps, watch, Server, SMALL_CASE};
use reqwest::StatusCode;
use serde_json::Value;
use sph_proto::{JobStatus, StreamMessage};

/// The statuses among `messages`, in order.
fn statuses(messages: &[StreamMessage]) -> Vec<JobStatus> {
    messages
        .iter()
        .filter_map(|m| match m {
            StreamMessage::Status(s) => Some(s.status),
            _ => None,
        })
        .collect()
}

#[tokio::test]
async fn a_finished_job_streams_the_steps_from_k_once_each() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Succeeded);
    assert!(done.step > 150, "{} steps", done.step);
    // The hub is gone once the job has ended: these streams are read from the recording.
    tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    let url = |query: &str| server.ws(&format!("/v1/jobs/{}/stream?{query}", job.id));

    let (all, closed) = watch(&url("")).await;
    assert!(closed);
    for k in [0, 1, 150, done.step] {
        let (messages, closed) = watch(&url(&format!("from_step={k}"))).await;
        assert!(closed, "from_step={k}");
        assert_eq!(steps(&messages), (k..=done.step).collect::<Vec<_>>());
        assert_eq!(statuses(&messages), statuses(&all), "from_step={k}");
        assert_eq!(final_status(&messages), JobStatus::Succeeded);
        // The same messages as the whole stream's, from step K on.
        let from_k: Vec<_> = all
            .iter()
            .filter(|m| !matches!(m, StreamMessage::Diagnostics(d) if d.step < k))
            .cloned()
            .collect();
        assert_eq!(messages, from_k, "from_step={k}");
    }
    // Beyond the last step: the statuses only.
    let (messages, closed) = watch(&url(&format!("from_step={}", done.step + 1))).await;
    assert!(closed);
    assert!(steps(&messages).is_empty());
    assert_eq!(final_status(&messages), JobStatus::Succeeded);
    // With `every`: the multiples from K on and the last step.
    let (messages, _) = watch(&url("from_step=101&every=50")).await;
    let mut expected: Vec<u64> = (150..=done.step).step_by(50).collect();
    if done.step % 50 != 0 {
        expected.push(done.step);
    }
    assert_eq!(steps(&messages), expected);
    server.stop().await;
}

/// Watchers of a running job from a step before the hub's tail (read from the `.partial`),
/// inside or just after it, and far ahead of the job (waiting for it live), with the hub's
/// tail short (`Some`) or long enough to hold every step (`None`).
#[tokio::test]
async fn a_running_job_streams_the_steps_from_k_once_each() {
    for tail in [Some(32), None] {
        let data = tempfile::tempdir().unwrap();
        let mut cfg = config(data.path());
        if let Some(tail) = tail {
            cfg.stream_tail = tail;
        }
        let server = Server::start(cfg).await;
        // 1600 particles, about 2000 steps.
        let job = server.submit(&refined_case(8, 0.3)).await;
        let joined = server.wait_until(&job.id, |j| j.step >= 300).await;
        let starts = [100, joined.step, joined.step + 1, joined.step + 1000];
        let watchers: Vec<_> = starts
            .iter()
            .map(|k| {
                let url = server.ws(&format!("/v1/jobs/{}/stream?from_step={k}", job.id));
                tokio::spawn(async move { watch(&url).await })
            })
            .collect();
        let mut got = Vec::new();
        for w in watchers {
            got.push(w.await.unwrap());
        }
        let done = server.wait_finished(&job.id).await;
        assert_eq!(joined.status, JobStatus::Running, "tail {tail:?}");
        assert_eq!(done.status, JobStatus::Succeeded);
        assert!(done.step > joined.step + 1000, "{} steps", done.step);
        for (k, (messages, closed)) in starts.iter().zip(&got) {
            assert!(closed, "from_step={k}, tail {tail:?}");
            assert!(
                !messages
                    .iter()
                    .any(|m| matches!(m, StreamMessage::Lagged { .. })),
                "from_step={k}, tail {tail:?}: lagged"
            );
            assert_eq!(
                steps(messages),
                (*k..=done.step).collect::<Vec<_>>(),
                "from_step={k}, tail {tail:?}"
            );
            // The statuses before step 0 are sent too, and the terminal one ends the stream.
            assert_eq!(
                statuses(messages)[..2],
                [JobStatus::Queued, JobStatus::Running]
            );
            assert_eq!(final_status(messages), JobStatus::Succeeded);
        }
        server.stop().await;
    }
}

#[tokio::test]
async fn a_bad_from_step_is_a_400_naming_it() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    server.wait_finished(&job.id).await;
    for bad in ["-1", "abc", "1.5", "", "99999999999999999999999"] {
        let r = server
            .get(&format!("/v1/jobs/{}/stream?from_step={bad}", job.id))
            .await;
        assert_eq!(r.status(), StatusCode::BAD_REQUEST, "from_step={bad}");
        assert_eq!(
            r.headers()["content-type"],
            "application/problem+json",
            "from_step={bad}"
        );
        let problem: Value = r.json().await.unwrap();
        assert_eq!(problem["status"], 400);
        let detail = problem["detail"].as_str().unwrap();
        assert!(detail.contains("from_step"), "from_step={bad}: {detail}");
    }
    // Combined with a bad `every`, each is still named.
    let r = server
        .get(&format!("/v1/jobs/{}/stream?from_step=3&every=0", job.id))
        .await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let problem: Value = r.json().await.unwrap();
    assert!(problem["detail"].as_str().unwrap().contains("every"));
    server.stop().await;
}
