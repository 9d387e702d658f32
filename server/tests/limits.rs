//! The frame limit (`--max-frames`, issue #12): a case asking for more output frames than the
//! server allows is a 422 naming `/output/frame_interval`, before it can hold a job slot.

mod common;

use common::{config, Server, SMALL_CASE};
use reqwest::StatusCode;
use serde_json::Value;

#[tokio::test]
async fn more_frames_than_the_limit_is_a_422_at_the_frame_interval() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.max_frames = 10;
    let server = Server::start(cfg).await;
    let post = |body: String| server.http.post(server.url("/v1/jobs")).body(body).send();

    // 0.3 / 0.05 + 1 = 7 frames: accepted.
    let r = post(SMALL_CASE.to_string()).await.unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);

    // 0.3 / 0.01 + 1 = 31 frames.
    let many = SMALL_CASE.replace(r#""frame_interval": 0.05"#, r#""frame_interval": 0.01"#);
    assert_ne!(many, SMALL_CASE);
    let r = post(many).await.unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let problem: Value = r.json().await.unwrap();
    assert_eq!(
        problem["errors"][0]["pointer"], "/output/frame_interval",
        "{problem}"
    );
    let detail = problem["errors"][0]["detail"].as_str().unwrap();
    assert!(
        detail.contains("asks for 31 frames") && detail.contains("more than the limit 10"),
        "{detail}"
    );

    // Issue #12's case: 1e-300 held a job at step 1 for good; now it never starts.
    let tiny = SMALL_CASE.replace(r#""frame_interval": 0.05"#, r#""frame_interval": 1e-300"#);
    let r = post(tiny).await.unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let problem: Value = r.json().await.unwrap();
    assert_eq!(
        problem["errors"][0]["pointer"], "/output/frame_interval",
        "{problem}"
    );
}
