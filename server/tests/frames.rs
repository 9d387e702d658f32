//! The dashboard's data API through a real server: the presets, a job's frame list and its
//! frames in the binary format (against the recording read back), the parameters' errors, and
//! the `frame` messages of `?frames=true` on a running job's stream and a replay.

mod common;

use std::time::{Duration, Instant};

use common::{case_until, config, refined_case, steps, Server};
use futures_util::StreamExt;
use reqwest::StatusCode;
use sph_engine::Frame;
use sph_proto::{JobStatus, StreamMessage};
use sph_runner::recording::{self, Recording};
use tokio_tungstenite::tungstenite::Message;

const SOD_1D: &str = include_str!("../../cases/sod_1d.json");

/// An encoded frame: its JSON header and its columns, each as the f64 values (f32 widened).
struct Decoded {
    header: serde_json::Value,
    columns: Vec<Vec<f64>>,
}

fn decode(bytes: &[u8]) -> Decoded {
    assert_eq!(&bytes[..4], b"SPHF");
    let h = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
    let header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + h]).unwrap();
    let body = (8 + h).next_multiple_of(8);
    assert!(bytes[8 + h..body].iter().all(|&b| b == 0));
    let n = header["particles"].as_u64().unwrap() as usize;
    let width = match header["precision"].as_str().unwrap() {
        "f32" => 4,
        "f64" => 8,
        other => panic!("precision {other}"),
    };
    let fields = header["fields"].as_array().unwrap().len();
    assert_eq!(
        bytes.len(),
        body + fields * n * width,
        "nothing after the columns"
    );
    let columns = bytes[body..]
        .chunks_exact(n * width)
        .map(|column| {
            column
                .chunks_exact(width)
                .map(|v| match width {
                    4 => f64::from(f32::from_le_bytes(v.try_into().unwrap())),
                    _ => f64::from_le_bytes(v.try_into().unwrap()),
                })
                .collect()
        })
        .collect();
    Decoded { header, columns }
}

/// The recorded values of `field`, as the format names it.
fn values(frame: &Frame, field: &str) -> Vec<f64> {
    let axis = |v: &[[f64; 3]], k: usize| v.iter().map(|a| a[k]).collect();
    match field {
        "x" => axis(&frame.x, 0),
        "y" => axis(&frame.x, 1),
        "z" => axis(&frame.x, 2),
        "vx" => axis(&frame.v, 0),
        "vy" => axis(&frame.v, 1),
        "vz" => axis(&frame.v, 2),
        "rho" => frame.rho.to_vec(),
        "p" => frame.p.to_vec(),
        "u" => frame.u.to_vec(),
        "h" => frame.h.to_vec(),
        "m" => frame.m.to_vec(),
        other => panic!("field {other}"),
    }
}

async fn fetch(server: &Server, path: &str) -> Decoded {
    let r = server.get(path).await;
    assert_eq!(
        r.status(),
        StatusCode::OK,
        "{path}: {}",
        r.text().await.unwrap()
    );
    assert_eq!(r.headers()["content-type"], "application/x-sph-frame");
    decode(&r.bytes().await.unwrap())
}

/// A finished sod_1d job and its recording, read back whole.
async fn finished_sod(server: &Server, data: &std::path::Path) -> (String, Recording) {
    let job = server.submit(SOD_1D).await;
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Succeeded);
    let path = data.join("jobs").join(&job.id).join("recording.mcap");
    (job.id, recording::read(&path).unwrap())
}

#[tokio::test]
async fn a_finished_jobs_frames_are_its_recordings() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let (id, rec) = finished_sod(&server, data.path()).await;
    assert!(rec.frames.len() > 10);

    let r = server.get(&format!("/v1/jobs/{id}/frames")).await;
    assert_eq!(r.status(), StatusCode::OK);
    let list: serde_json::Value = r.json().await.unwrap();
    assert_eq!(list["dimension"], 1);
    assert_eq!(list["complete"], true);
    let fields: Vec<&str> = list["fields"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(
        fields,
        ["x", "y", "z", "vx", "vy", "vz", "rho", "p", "u", "h", "m"]
    );
    let frames = list["frames"].as_array().unwrap();
    assert_eq!(frames.len(), rec.frames.len());
    for (k, (listed, recorded)) in frames.iter().zip(&rec.frames).enumerate() {
        assert_eq!(listed["index"], k);
        assert_eq!(listed["step"], recorded.step);
        assert_eq!(listed["t"].as_f64(), Some(recorded.t));
        assert_eq!(listed["particles"], recorded.rho.len());
    }

    // Two fields at f64: the recorded values bit for bit, with their ranges.
    let k = rec.frames.len() / 2;
    let recorded = &rec.frames[k];
    let got = fetch(
        &server,
        &format!("/v1/jobs/{id}/frames/{k}?fields=x,rho&precision=f64"),
    )
    .await;
    assert_eq!(got.header["index"], k);
    assert_eq!(got.header["step"], recorded.step);
    assert_eq!(got.header["t"].as_f64(), Some(recorded.t));
    assert_eq!(got.header["particles"], recorded.rho.len());
    assert_eq!(got.header["dimension"], 1);
    assert_eq!(got.header["precision"], "f64");
    for (c, name) in ["x", "rho"].into_iter().enumerate() {
        let expected = values(recorded, name);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got.columns[c]), bits(&expected), "{name}");
        let field = &got.header["fields"][c];
        assert_eq!(field["name"], name);
        let min = expected.iter().copied().fold(f64::INFINITY, f64::min);
        let max = expected.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(field["min"].as_f64(), Some(min), "{name} min");
        assert_eq!(field["max"].as_f64(), Some(max), "{name} max");
        assert!(min < max, "{name} varies along the tube");
    }

    // The default: every recorded field at f32, each the f64 value cast.
    let got = fetch(&server, &format!("/v1/jobs/{id}/frames/{k}")).await;
    assert_eq!(got.header["precision"], "f32");
    for (c, name) in fields.iter().enumerate() {
        assert_eq!(got.header["fields"][c]["name"], *name);
        let cast: Vec<f64> = values(recorded, name)
            .iter()
            .map(|&v| f64::from(v as f32))
            .collect();
        assert_eq!(got.columns[c], cast, "{name}");
    }

    // `speed`, derived.
    let got = fetch(
        &server,
        &format!("/v1/jobs/{id}/frames/{k}?fields=speed&precision=f64"),
    )
    .await;
    let speed: Vec<f64> = recorded
        .v
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .collect();
    assert_eq!(got.columns[0], speed);

    // `latest` is the last frame.
    let last = rec.frames.len() - 1;
    let got = fetch(
        &server,
        &format!("/v1/jobs/{id}/frames/latest?fields=rho&precision=f64"),
    )
    .await;
    assert_eq!(got.header["index"], last);
    assert_eq!(got.columns[0], *rec.frames[last].rho);

    // The walls' frames, listed the same way.
    let r = server
        .get(&format!("/v1/jobs/{id}/frames?kind=boundary"))
        .await;
    let boundary: serde_json::Value = r.json().await.unwrap();
    assert_eq!(
        boundary["frames"].as_array().unwrap().len(),
        rec.boundary.len()
    );
    server.stop().await;
}

/// The problem's detail of a refused request with `status`.
async fn refused(server: &Server, path: &str, status: StatusCode) -> String {
    let r = server.get(path).await;
    assert_eq!(r.status(), status, "{path}");
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let problem: serde_json::Value = r.json().await.unwrap();
    problem["detail"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn bad_parameters_are_refused_naming_them() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let (id, rec) = finished_sod(&server, data.path()).await;
    let frames = format!("/v1/jobs/{id}/frames");
    let bad = StatusCode::BAD_REQUEST;
    let detail = refused(&server, &format!("{frames}/0?fields=x,temperature"), bad).await;
    assert!(
        detail.contains("fields") && detail.contains("temperature"),
        "{detail}"
    );
    let detail = refused(&server, &format!("{frames}/0?fields=x,x"), bad).await;
    assert!(
        detail.contains("fields") && detail.contains("twice"),
        "{detail}"
    );
    let detail = refused(&server, &format!("{frames}/0?precision=f16"), bad).await;
    assert!(
        detail.contains("precision") && detail.contains("f16"),
        "{detail}"
    );
    let detail = refused(&server, &format!("{frames}/0?kind=walls"), bad).await;
    assert!(
        detail.contains("kind") && detail.contains("walls"),
        "{detail}"
    );
    let detail = refused(&server, &format!("{frames}?kind=walls"), bad).await;
    assert!(detail.contains("kind"), "{detail}");
    let detail = refused(&server, &format!("{frames}/0?colour=rho"), bad).await;
    assert!(detail.contains("colour"), "{detail}");
    let detail = refused(&server, &format!("{frames}/first"), bad).await;
    assert!(detail.contains("latest"), "{detail}");

    let n = rec.frames.len();
    let detail = refused(&server, &format!("{frames}/{n}"), StatusCode::NOT_FOUND).await;
    assert!(detail.contains(&format!("has {n} frames")), "{detail}");
    refused(
        &server,
        "/v1/jobs/01ARZ3NDEKTSV4RRFFQ69G5FAV/frames",
        StatusCode::NOT_FOUND,
    )
    .await;
    refused(
        &server,
        "/v1/jobs/01ARZ3NDEKTSV4RRFFQ69G5FAV/frames/0",
        StatusCode::NOT_FOUND,
    )
    .await;
    server.stop().await;
}

/// Reads `ws` until `done` holds for the messages so far, or the stream ends.
async fn read_until(
    ws: &mut tokio_tungstenite::WebSocketStream<
        tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>,
    >,
    messages: &mut Vec<StreamMessage>,
    done: impl Fn(&[StreamMessage]) -> bool,
) {
    while !done(messages) {
        match ws.next().await {
            Some(Ok(Message::Text(t))) => messages.push(serde_json::from_str(t.as_str()).unwrap()),
            Some(Ok(Message::Close(_))) | None => return,
            Some(Ok(_)) => {}
            Some(Err(e)) => panic!("{e}"),
        }
    }
}

fn frame_indices(messages: &[StreamMessage]) -> Vec<u64> {
    messages
        .iter()
        .filter_map(|m| match m {
            StreamMessage::Frame(f) => Some(f.index),
            _ => None,
        })
        .collect()
}

#[tokio::test]
async fn a_running_jobs_frames_can_be_fetched_as_soon_as_announced() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    // 3200 particles, a frame every 0.05 s of simulated time (about 1 s apart), until cancelled.
    let job = server.submit(&refined_case(16, 1000.0)).await;
    // Queued behind it (one run slot): cancelled before it ran, so it has no frames.
    let never = server.submit(&case_until(0.3)).await;
    assert_eq!(
        server.cancel(&never.id).await.status(),
        StatusCode::ACCEPTED
    );
    let r = server.get(&format!("/v1/jobs/{}/frames", never.id)).await;
    let list: serde_json::Value = r.json().await.unwrap();
    assert_eq!(list["frames"].as_array().unwrap().len(), 0);
    assert_eq!(list["complete"], true);

    let url = server.ws(&format!("/v1/jobs/{}/stream", job.id));
    let (mut with, _) = tokio_tungstenite::connect_async(format!("{url}?frames=true"))
        .await
        .unwrap();
    let (mut without, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
    let mut heard = Vec::new();
    let mut fetched = 0;
    while fetched < 4 {
        let seen = heard.len();
        read_until(&mut with, &mut heard, |m| m.len() > seen).await;
        let Some(StreamMessage::Frame(f)) = heard.last().cloned() else {
            assert!(heard.len() > seen, "the stream ended early");
            continue;
        };
        // At once: the newest comes from memory, so no waiting for the recorder's flush.
        let asked = Instant::now();
        let path = format!("/v1/jobs/{}/frames/{}?fields=x,rho", job.id, f.index);
        let got = fetch(&server, &path).await;
        assert_eq!(got.header["index"], f.index);
        assert_eq!(got.header["step"], f.step);
        assert_eq!(got.header["particles"], f.particles);
        // (A frame served after waiting for the recorder's flush would take up to 2 s.)
        assert!(
            asked.elapsed() < Duration::from_millis(1500),
            "{:?}",
            asked.elapsed()
        );
        fetched += 1;
    }
    let announced = frame_indices(&heard);
    assert_eq!(
        announced[..4],
        [0, 1, 2, 3],
        "every frame from the first, in order"
    );

    // The list of a running job: not complete, every frame announced so far in it.
    let r = server.get(&format!("/v1/jobs/{}/frames", job.id)).await;
    let list: serde_json::Value = r.json().await.unwrap();
    assert_eq!(list["complete"], false);
    assert!(list["frames"].as_array().unwrap().len() >= announced.len());
    // An earlier frame, from the `.partial` (waiting for its flush if need be).
    let first = fetch(&server, &format!("/v1/jobs/{}/frames/0?fields=m", job.id)).await;
    assert_eq!(first.header["step"], 0);

    assert_eq!(server.cancel(&job.id).await.status(), StatusCode::ACCEPTED);
    let mut rest = Vec::new();
    read_until(&mut without, &mut rest, |_| false).await;
    read_until(&mut with, &mut heard, |_| false).await;
    assert!(
        frame_indices(&rest).is_empty(),
        "no frames unless asked for"
    );
    assert!(steps(&rest).len() > 10);
    // Both watchers got the same steps (unless one fell behind); the frames were extra.
    let lagged = |m: &[StreamMessage]| m.iter().any(|m| matches!(m, StreamMessage::Lagged { .. }));
    if !lagged(&rest) && !lagged(&heard) {
        assert_eq!(steps(&rest), steps(&heard));
    }
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Cancelled);
    server.stop().await;
}

#[tokio::test]
async fn a_replay_with_frames_announces_each_recorded_frame() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let (id, rec) = finished_sod(&server, data.path()).await;
    for route in ["replay?speed=0&", "stream?"] {
        let url = server.ws(&format!("/v1/jobs/{id}/{route}frames="));
        let (with, _) = common::watch(&format!("{url}true")).await;
        let (without, _) = common::watch(&format!("{url}false")).await;
        let expected: Vec<u64> = (0..rec.frames.len() as u64).collect();
        assert_eq!(frame_indices(&with), expected, "{route}");
        assert!(frame_indices(&without).is_empty(), "{route}");
        assert_eq!(steps(&with), steps(&without), "{route}");
        // Each frame message follows its step's diagnostics.
        for (i, m) in with.iter().enumerate() {
            if let StreamMessage::Frame(f) = m {
                let frame = &rec.frames[f.index as usize];
                assert_eq!((f.step, f.t), (frame.step, frame.t));
                assert!(matches!(&with[i - 1], StreamMessage::Diagnostics(d) if d.step == f.step));
            }
        }
    }
    server.stop().await;
}

#[tokio::test]
async fn the_presets_are_the_case_files() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let r = server.get("/v1/presets").await;
    assert_eq!(r.status(), StatusCode::OK);
    let presets: Vec<serde_json::Value> = r.json().await.unwrap();
    let sod = presets.iter().find(|p| p["name"] == "sod_1d").unwrap();
    assert_eq!(sod["title"], "sod_1d");
    assert_eq!(sod["dimension"], 1);
    assert_eq!(sod["reference"], "shock_tube");
    let sedov = presets
        .iter()
        .find(|p| p["name"] == "extreme/sedov_2d")
        .unwrap();
    assert_eq!(sedov["dimension"], 2);

    let r = server.get("/v1/presets/sod_1d").await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()["content-type"], "application/json");
    assert_eq!(r.text().await.unwrap(), SOD_1D);
    let r = server.get("/v1/presets/extreme/sedov_2d").await;
    assert_eq!(
        r.text().await.unwrap(),
        include_str!("../../cases/extreme/sedov_2d.json")
    );
    for missing in [
        "nope",
        "extreme/nope",
        "..%2FCargo.toml",
        "extreme%2F..%2Fsod_1d",
    ] {
        let detail = refused(
            &server,
            &format!("/v1/presets/{missing}"),
            StatusCode::NOT_FOUND,
        )
        .await;
        assert!(detail.contains("preset"), "{detail}");
    }
    server.stop().await;
}

#[tokio::test]
async fn a_continued_job_numbers_its_frames_after_the_recorded_ones() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(&refined_case(4, 0.1)).await;
    assert_eq!(
        server.wait_finished(&job.id).await.status,
        JobStatus::Succeeded
    );
    let list: serde_json::Value = server
        .get(&format!("/v1/jobs/{}/frames", job.id))
        .await
        .json()
        .await
        .unwrap();
    let before = list["frames"].as_array().unwrap().len() as u64;
    let r = server
        .http
        .post(server.url(&format!("/v1/jobs/{}/continue", job.id)))
        .body(r#"{"end": 0.3}"#)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let url = server.ws(&format!("/v1/jobs/{}/stream?frames=true", job.id));
    let (heard, _) = common::watch(&url).await;
    assert_eq!(
        server.wait_finished(&job.id).await.status,
        JobStatus::Succeeded
    );
    let path = data
        .path()
        .join("jobs")
        .join(&job.id)
        .join("recording.mcap");
    let rec = recording::read(&path).unwrap();
    let announced: Vec<_> = heard
        .iter()
        .filter_map(|m| match m {
            StreamMessage::Frame(f) => Some(*f),
            _ => None,
        })
        .collect();
    assert!(
        announced.iter().any(|f| f.index >= before),
        "frames of the continued run: {heard:?}"
    );
    for f in &announced {
        let frame = &rec.frames[f.index as usize];
        assert_eq!((f.step, f.t), (frame.step, frame.t), "frame {}", f.index);
    }
    let last = announced.last().unwrap();
    assert_eq!(last.index as usize, rec.frames.len() - 1);
    server.stop().await;
}
