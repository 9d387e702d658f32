//! `GET /v1/jobs/{id}/reference`: the panels of a recorded frame against the case's reference
//! (the ones `sph plot` draws) and the norms `sph_runner` reports for the run up to it; 404 for
//! a case without a reference, a frame not recorded or a recording lost; 400 naming a bad
//! parameter; a running job's `.partial` read as far as it is flushed.

mod common;

use std::path::Path;

use common::{config, Server, SMALL_CASE};
use reqwest::StatusCode;
use serde_json::Value;
use sph_engine::Frame;
use sph_proto::JobStatus;

const SOD_1D: &str = include_str!("../../cases/sod_1d.json");
const DAM_BREAK_2D: &str = include_str!("../../cases/dam_break_2d.json");

/// `case` with its end time replaced by `end`.
fn ending_at(case: &str, end: f64) -> String {
    let mut json: Value = serde_json::from_str(case).unwrap();
    json["time"]["end"] = end.into();
    json.to_string()
}

fn recorded_frames(data: &Path, id: &str) -> Vec<Frame<'static>> {
    let path = data.join("jobs").join(id).join("recording.mcap");
    sph_runner::recording::read(&path).unwrap().frames
}

async fn reference(server: &Server, id: &str, query: &str) -> reqwest::Response {
    server.get(&format!("/v1/jobs/{id}/reference{query}")).await
}

async fn panels_of(server: &Server, id: &str, query: &str) -> Value {
    let r = reference(server, id, query).await;
    assert_eq!(r.status(), StatusCode::OK, "{query}");
    assert_eq!(r.headers()["content-type"], "application/json");
    r.json().await.unwrap()
}

fn panel<'a>(panels: &'a Value, title_start: &str) -> &'a Value {
    panels["panels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["title"].as_str().unwrap().starts_with(title_start))
        .unwrap_or_else(|| panic!("no panel {title_start:?} in {panels}"))
}

fn series<'a>(panel: &'a Value, name: &str) -> &'a Value {
    panel["series"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("no series {name:?} in {}", panel["title"]))
}

fn norms(panels: &Value) -> Vec<(String, f64)> {
    panels["norms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            let value = n["value"].as_f64().expect("a number");
            (n["name"].as_str().unwrap().to_string(), value)
        })
        .collect()
}

fn named(errors: &[(&str, f64)]) -> Vec<(String, f64)> {
    errors.iter().map(|(n, v)| (n.to_string(), *v)).collect()
}

async fn problem(r: reqwest::Response, status: StatusCode) -> String {
    assert_eq!(r.status(), status);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let body: Value = r.json().await.unwrap();
    body["detail"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn a_sod_job_has_its_profiles_and_the_norms_sph_runner_reports() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SOD_1D).await;
    assert_eq!(
        server.wait_finished(&job.id).await.status,
        JobStatus::Succeeded
    );
    let frames = recorded_frames(data.path(), &job.id);
    let case = sph_proto::parse_case(SOD_1D, &Default::default()).unwrap();

    let latest = panels_of(&server, &job.id, "").await;
    assert_eq!(latest, panels_of(&server, &job.id, "?frame=latest").await);
    assert_eq!(latest["reference"], "shock_tube");
    let last = frames.last().unwrap();
    assert_eq!(latest["frame"]["index"], frames.len() - 1);
    assert_eq!(latest["frame"]["t"].as_f64(), Some(last.t));
    let density = panel(&latest, "Density");
    assert_eq!(density["x_label"], "x");
    assert_eq!(density["y_label"], "ρ");
    let dots = series(density, "particles");
    assert_eq!(dots["style"], "dots");
    assert_eq!(dots["points"].as_array().unwrap().len(), last.x.len());
    let exact = series(density, "exact (Riemann)");
    assert_eq!(exact["style"], "line");
    assert_eq!(latest["panels"].as_array().unwrap().len(), 4);
    // What the run's summary reports: the same norms, bit for bit.
    let summary = sph_runner::run(&case, &mut sph_runner::Quiet).unwrap();
    let run = summary.reference.expect("sod_1d is measured");
    assert_eq!(norms(&latest), named(&run.errors));
    assert_eq!(norms(&latest)[0].0, "l1_density");

    // An earlier frame: its own particles and norms.
    let k = frames.len() / 2;
    let middle = panels_of(&server, &job.id, &format!("?frame={k}")).await;
    assert_eq!(middle["frame"]["index"], k);
    assert_eq!(middle["frame"]["t"].as_f64(), Some(frames[k].t));
    let dots = series(panel(&middle, "Density"), "particles");
    assert_eq!(dots["points"].as_array().unwrap().len(), frames[k].x.len());
    let over = sph_runner::reference::reference_errors_over(&case, &frames[..=k]).unwrap();
    assert_eq!(norms(&middle), named(&over.errors));
    assert_ne!(norms(&middle), norms(&latest));

    let beyond = format!("?frame={}", frames.len());
    let detail = problem(
        reference(&server, &job.id, &beyond).await,
        StatusCode::NOT_FOUND,
    )
    .await;
    assert!(
        detail.contains(&format!("no frame {}", frames.len())),
        "{detail}"
    );
    for bad in ["?frame=last", "?frame=-1"] {
        let detail = problem(
            reference(&server, &job.id, bad).await,
            StatusCode::BAD_REQUEST,
        )
        .await;
        assert!(detail.starts_with("frame must be"), "{bad}: {detail}");
    }
    let detail = problem(
        reference(&server, &job.id, "?frames=1").await,
        StatusCode::BAD_REQUEST,
    )
    .await;
    assert!(detail.contains("frames"), "{detail}");

    // A recording lost behind the server's back.
    std::fs::remove_file(
        data.path()
            .join("jobs")
            .join(&job.id)
            .join("recording.mcap"),
    )
    .unwrap();
    let detail = problem(reference(&server, &job.id, "").await, StatusCode::NOT_FOUND).await;
    assert!(detail.contains("has no recording"), "{detail}");
    server.stop().await;
}

#[tokio::test]
async fn a_dam_break_has_one_front_point_per_frame() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(&ending_at(DAM_BREAK_2D, 0.15)).await;
    assert_eq!(
        server.wait_finished(&job.id).await.status,
        JobStatus::Succeeded
    );
    let frames = recorded_frames(data.path(), &job.id);
    assert_eq!(frames.len(), 4, "frames at t = 0, 0.05, 0.1, 0.15");
    let latest = panels_of(&server, &job.id, "").await;
    assert_eq!(latest["reference"], "dam_break");
    assert_eq!(latest["columns"], 2);
    let front = panel(&latest, "Surge front");
    assert_eq!(front["y_include"], serde_json::json!([0.0]));
    let sph = series(front, "SPH");
    assert_eq!(sph["style"], "line");
    assert_eq!(sph["markers"], true);
    let points = sph["points"].as_array().unwrap();
    assert_eq!(points.len(), frames.len(), "one point per frame");
    let t_star: Vec<f64> = points.iter().map(|p| p[0].as_f64().unwrap()).collect();
    assert!(t_star.windows(2).all(|w| w[0] < w[1]), "{t_star:?}");
    assert_eq!(series(front, "Martin & Moyce 1952")["style"], "squares");
    let first = panels_of(&server, &job.id, "?frame=1").await;
    let points = &series(panel(&first, "Surge front"), "SPH")["points"];
    assert_eq!(points.as_array().unwrap().len(), 2, "frames 0 and 1");
    server.stop().await;
}

#[tokio::test]
async fn a_case_without_a_reference_has_none() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    server.wait_finished(&job.id).await;
    let detail = problem(reference(&server, &job.id, "").await, StatusCode::NOT_FOUND).await;
    assert!(detail.contains("declares no reference"), "{detail}");
    let r = reference(&server, "01ARZ3NDEKTSV4RRFFQ69G5FAV", "").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    server.stop().await;
}

#[tokio::test]
async fn a_running_job_is_compared_as_far_as_it_is_recorded() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(&ending_at(SOD_1D, 50.0)).await;
    server
        .wait_until(&job.id, |j| j.status == JobStatus::Running)
        .await;
    let mut seen = None;
    for _ in 0..600 {
        let r = reference(&server, &job.id, "").await;
        if r.status() == StatusCode::OK {
            seen = Some(r.json::<Value>().await.unwrap());
            break;
        }
        let detail = problem(r, StatusCode::NOT_FOUND).await;
        assert!(detail.contains("not recorded a frame yet"), "{detail}");
        tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    }
    let seen = seen.expect("a frame of the running job within 30 s");
    assert_eq!(server.job(&job.id).await.status, JobStatus::Running);
    let k = seen["frame"]["index"].as_u64().unwrap();
    let same = panels_of(&server, &job.id, &format!("?frame={k}")).await;
    assert_eq!(same["frame"], seen["frame"]);
    assert_eq!(norms(&same), norms(&seen));
    server.cancel(&job.id).await;
    server.wait_finished(&job.id).await;
    server.stop().await;
}

#[tokio::test]
async fn the_reference_needs_the_read_token_and_a_read_slot() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.token = Some("s3cret".into());
    // No slot at all: every read of a recording is refused as busy.
    cfg.max_heavy_reads = 0;
    let server = Server::start(cfg).await;
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .bearer_auth("s3cret")
        .body(ending_at(SOD_1D, 0.02))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let id = r.json::<sph_proto::JobInfo>().await.unwrap().id;
    let path = format!("/v1/jobs/{id}/reference");
    let r = server.get(&path).await;
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    for _ in 0..6000 {
        let r = server.get_as(&format!("/v1/jobs/{id}"), "s3cret").await;
        let info: sph_proto::JobInfo = r.json().await.unwrap();
        if info.status.is_terminal() {
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(10)).await;
    }
    let r = server.get_as(&path, "s3cret").await;
    let detail = problem(r, StatusCode::SERVICE_UNAVAILABLE).await;
    assert!(detail.contains("max-heavy-reads"), "{detail}");
    server.stop().await;
}

/// Every frame a running job announces (`frame` messages of `?frames=true`) has its comparison
/// at once: the newest from the hub's memory, before the recorder flushes it (the dashboard
/// asks for it as soon as it hears of the frame).
#[tokio::test]
async fn an_announced_frame_of_a_running_job_is_compared_at_once() {
    use futures_util::StreamExt;
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    // Eight times finer than the preset: about 3600 particles, steps about 50 times slower.
    let case = SOD_1D
        .replace("0.00125", "0.00015625")
        .replace("\"spacing\": 0.01", "\"spacing\": 0.00125");
    let job = server.submit(&case).await;
    let url = server.ws(&format!("/v1/jobs/{}/stream?frames=true", job.id));
    let (mut ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    let mut compared = 0;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while compared < 3 && std::time::Instant::now() < deadline {
        let Some(Ok(message)) = ws.next().await else {
            break;
        };
        let Ok(text) = message.into_text() else {
            continue;
        };
        let value: Value = serde_json::from_str(text.as_str()).unwrap();
        if value["type"] != "frame" {
            continue;
        }
        let k = value["index"].as_u64().unwrap();
        let r = server
            .get(&format!("/v1/jobs/{}/reference?frame={k}", job.id))
            .await;
        assert_eq!(r.status(), StatusCode::OK, "frame {k}");
        let panels: Value = r.json().await.unwrap();
        assert_eq!(panels["frame"]["index"], k);
        assert_eq!(panels["frame"]["t"], value["t"]);
        compared += 1;
    }
    assert_eq!(compared, 3, "three frames announced and compared");
    server.cancel(&job.id).await;
    server.wait_finished(&job.id).await;
    server.stop().await;
}
