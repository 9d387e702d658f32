//! A real `sphd` on 127.0.0.1:0 with a temporary data directory, an HTTP client and a
//! WebSocket watcher for the integration tests.
#![allow(dead_code)] // each test file uses its own part of this

use std::net::SocketAddr;
use std::path::Path;
use std::time::Duration;

use futures_util::StreamExt;
use reqwest::StatusCode;
use sph_proto::{JobInfo, JobList, JobStatus, StreamMessage};
use sph_runner::recording::{self, Recording};
use sph_server::Config;
use tokio::sync::oneshot;
use tokio::task::JoinHandle;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::handshake::client::Request;
use tokio_tungstenite::tungstenite::http::HeaderValue;
use tokio_tungstenite::tungstenite::protocol::frame::coding::CloseCode;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

/// A 1D shock tube of 200 particles that ends after about 260 steps.
pub const SMALL_CASE: &str = r#"{
  "name": "small_1d",
  "dimension": 1,
  "domain": { "min": [-0.5], "max": [0.5], "boundaries": ["wall"] },
  "particles": [
    { "box": { "min": [-0.5], "max": [0.0] }, "spacing": 0.004, "density": 1.0, "pressure": 1.0 },
    { "box": { "min": [0.0], "max": [0.5] }, "spacing": 0.0066666666666666666,
      "density": 0.6, "pressure": 0.5 }
  ],
  "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } } },
  "time": { "end": 0.3 },
  "output": { "frame_interval": 0.05 }
}"#;

/// The small case with another end time (a long one runs until it is cancelled).
pub fn case_until(end: f64) -> String {
    SMALL_CASE.replace(r#""end": 0.3"#, &format!(r#""end": {end:?}"#))
}

/// The small case with `spacing` divided by `refine` (more particles and more, shorter steps).
pub fn refined_case(refine: u32, end: f64) -> String {
    case_until(end)
        .replace("0.004", &format!("{:?}", 0.004 / f64::from(refine)))
        .replace(
            "0.0066666666666666666",
            &format!("{:?}", 0.02 / 3.0 / f64::from(refine)),
        )
}

/// A configuration for tests: one rayon thread, everything else default.
pub fn config(data: &Path) -> Config {
    let mut config = Config::with_data(data);
    config.threads = 1;
    config
}

/// A running server.
pub struct Server {
    pub addr: SocketAddr,
    pub http: reqwest::Client,
    shutdown: Option<oneshot::Sender<()>>,
    task: JoinHandle<anyhow::Result<()>>,
}

impl Server {
    pub async fn start(config: Config) -> Server {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let (shutdown, stop) = oneshot::channel();
        let task = tokio::spawn(sph_server::serve_until(listener, config, async {
            let _ = stop.await;
        }));
        let server = Server {
            addr,
            http: reqwest::Client::new(),
            shutdown: Some(shutdown),
            task,
        };
        for _ in 0..500 {
            if let Ok(r) = server.http.get(server.url("/v1/health")).send().await {
                if r.status() == StatusCode::OK {
                    return server;
                }
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        panic!("the server did not come up");
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.addr)
    }

    pub fn ws(&self, path: &str) -> String {
        format!("ws://{}{path}", self.addr)
    }

    /// Stops serving (requests in flight finish).
    pub async fn stop(mut self) {
        if let Some(s) = self.shutdown.take() {
            let _ = s.send(());
        }
        self.task.await.unwrap().unwrap();
    }

    /// Submits a case; panics unless it is accepted.
    pub async fn submit(&self, case: &str) -> JobInfo {
        let r = self
            .http
            .post(self.url("/v1/jobs"))
            .body(case.to_string())
            .send()
            .await
            .unwrap();
        assert_eq!(
            r.status(),
            StatusCode::ACCEPTED,
            "{}",
            r.text().await.unwrap()
        );
        r.json().await.unwrap()
    }

    /// `GET path`, the answer whatever its status.
    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.http.get(self.url(path)).send().await.unwrap()
    }

    /// `GET path` with `Authorization: Bearer token`.
    pub async fn get_as(&self, path: &str, token: &str) -> reqwest::Response {
        let r = self.http.get(self.url(path)).bearer_auth(token);
        r.send().await.unwrap()
    }

    /// `GET /v1/jobs`: the first page of jobs, newest first.
    pub async fn list(&self) -> JobList {
        let r = self.get("/v1/jobs").await;
        assert_eq!(r.status(), StatusCode::OK);
        r.json().await.unwrap()
    }

    pub async fn job(&self, id: &str) -> JobInfo {
        let r = self
            .http
            .get(self.url(&format!("/v1/jobs/{id}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        r.json().await.unwrap()
    }

    /// Polls the job until `done` holds (at most a minute).
    pub async fn wait_until(&self, id: &str, done: impl Fn(&JobInfo) -> bool) -> JobInfo {
        for _ in 0..6000 {
            let info = self.job(id).await;
            if done(&info) {
                return info;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        panic!("job {id} did not get there: {:?}", self.job(id).await);
    }

    pub async fn wait_finished(&self, id: &str) -> JobInfo {
        self.wait_until(id, |j| j.status.is_terminal()).await
    }

    pub async fn cancel(&self, id: &str) -> reqwest::Response {
        self.http
            .post(self.url(&format!("/v1/jobs/{id}/cancel")))
            .send()
            .await
            .unwrap()
    }

    /// The job's `/diagnostics`, parsed.
    pub async fn diagnostics(&self, id: &str) -> Vec<StreamMessage> {
        let r = self
            .http
            .get(self.url(&format!("/v1/jobs/{id}/diagnostics")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        assert_eq!(r.headers()["content-type"], "application/x-ndjson");
        let text = r.text().await.unwrap();
        text.lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    }
}

/// Everything a WebSocket watcher of `url` receives, and whether the stream ended with a
/// normal close frame.
pub async fn watch(url: &str) -> (Vec<StreamMessage>, bool) {
    let (ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    read_socket(ws).await
}

/// A WebSocket handshake request for `url` with extra `headers`.
pub fn ws_request(url: &str, headers: &[(&'static str, &str)]) -> Request {
    let mut request = url.into_client_request().unwrap();
    for (name, value) in headers {
        request
            .headers_mut()
            .insert(*name, HeaderValue::from_str(value).unwrap());
    }
    request
}

/// Everything an open WebSocket receives until it closes, and whether it closed normally.
pub async fn read_socket(
    mut ws: WebSocketStream<MaybeTlsStream<tokio::net::TcpStream>>,
) -> (Vec<StreamMessage>, bool) {
    let mut messages = Vec::new();
    while let Some(m) = ws.next().await {
        match m.unwrap() {
            Message::Text(text) => messages.push(serde_json::from_str(text.as_str()).unwrap()),
            Message::Close(frame) => {
                let normal = frame.is_some_and(|f| f.code == CloseCode::Normal);
                return (messages, normal);
            }
            _ => {}
        }
    }
    (messages, false)
}

/// The step numbers of the diagnostics among `messages`.
pub fn steps(messages: &[StreamMessage]) -> Vec<u64> {
    messages
        .iter()
        .filter_map(|m| match m {
            StreamMessage::Diagnostics(d) => Some(d.step),
            _ => None,
        })
        .collect()
}

/// The status of the last message, which must be a status.
pub fn final_status(messages: &[StreamMessage]) -> JobStatus {
    match messages.last() {
        Some(StreamMessage::Status(s)) => s.status,
        other => panic!("the stream ends with {other:?}, not a status"),
    }
}

/// Runs the real `sphd` binary; returns it and its address (read from its log).
pub fn spawn_sphd(data: &Path) -> (std::process::Child, String) {
    spawn_sphd_with(data, &[])
}

/// `spawn_sphd` with more flags.
pub fn spawn_sphd_with(data: &Path, flags: &[&str]) -> (std::process::Child, String) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sphd"))
        .args(["--bind", "127.0.0.1:0", "--threads", "1"])
        .args(flags)
        .arg("--data")
        .arg(data)
        .env("RUST_LOG", "info")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::BufRead;
    let mut lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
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

/// The same case run in-process without interruption nor checkpoints.
pub fn uninterrupted(case_json: &str, dir: &Path) -> Recording {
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

/// Every step's diagnostics once, in order, every frame, the walls and the statuses of `got`
/// equal `want`'s.
pub fn assert_same_recording(got: &Recording, want: &Recording) {
    let steps: Vec<u64> = got.diagnostics.iter().map(|d| d.step).collect();
    assert_eq!(
        steps,
        (0..want.diagnostics.len() as u64).collect::<Vec<_>>(),
        "every step once, in order"
    );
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
