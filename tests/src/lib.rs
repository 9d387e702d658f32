//! The end-to-end test harness: a real `sphd` on 127.0.0.1:0 with a temporary data directory,
//! and helpers to drive it. The tests themselves are in `tests/` (and `client/tests/remote.rs`).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use sph_proto::{JobInfo, StreamMessage};

/// A running server; stopped when dropped.
#[derive(Debug)]
pub struct Server {
    pub url: String,
    pub data: tempfile::TempDir,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Server {
    pub fn start() -> Server {
        Self::start_in(tempfile::tempdir().unwrap())
    }

    pub fn start_in(data: tempfile::TempDir) -> Server {
        Self::start_configured(data, |_| {})
    }

    /// A server whose configuration `configure` changes first (a token, say).
    pub fn start_with(configure: impl FnOnce(&mut sph_server::Config)) -> Server {
        Self::start_configured(tempfile::tempdir().unwrap(), configure)
    }

    fn start_configured(
        data: tempfile::TempDir,
        configure: impl FnOnce(&mut sph_server::Config),
    ) -> Server {
        let mut config = sph_server::Config::with_data(data.path());
        config.threads = 2;
        configure(&mut config);
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let (addr_tx, addr_rx) = std::sync::mpsc::channel();
        let thread = std::thread::spawn(move || {
            let rt = tokio::runtime::Runtime::new().unwrap();
            rt.block_on(async move {
                let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
                addr_tx.send(listener.local_addr().unwrap()).unwrap();
                sph_server::serve_until(listener, config, async {
                    let _ = rx.await;
                })
                .await
                .unwrap();
            });
        });
        let addr = addr_rx.recv_timeout(Duration::from_secs(30)).unwrap();
        let url = format!("http://{addr}");
        let deadline = Instant::now() + Duration::from_secs(30);
        while reqwest::blocking::get(format!("{url}/v1/health"))
            .map(|r| r.status().as_u16())
            .ok()
            != Some(200)
        {
            assert!(Instant::now() < deadline, "server did not come up");
            std::thread::sleep(Duration::from_millis(20));
        }
        Server {
            url,
            data,
            stop: Some(tx),
            thread: Some(thread),
        }
    }

    /// Stops the server and returns its data directory.
    pub fn stop(mut self) -> tempfile::TempDir {
        self.shutdown();
        let dir = tempfile::tempdir().unwrap();
        std::mem::replace(&mut self.data, dir)
    }

    fn shutdown(&mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    pub fn ws(&self, path: &str) -> String {
        format!("{}{path}", self.url.replacen("http", "ws", 1))
    }

    pub fn submit(&self, case_json: &str) -> JobInfo {
        let r = reqwest::blocking::Client::new()
            .post(format!("{}/v1/jobs", self.url))
            .header("content-type", "application/json")
            .body(case_json.to_owned())
            .send()
            .unwrap();
        assert_eq!(r.status().as_u16(), 202, "{}", r.text().unwrap_or_default());
        r.json().unwrap()
    }

    pub fn job(&self, id: &str) -> JobInfo {
        reqwest::blocking::get(format!("{}/v1/jobs/{id}", self.url))
            .unwrap()
            .json()
            .unwrap()
    }

    /// Polls until the job reaches a terminal status.
    pub fn wait(&self, id: &str) -> JobInfo {
        let deadline = Instant::now() + Duration::from_secs(300);
        loop {
            let j = self.job(id);
            if j.status.is_terminal() {
                return j;
            }
            assert!(Instant::now() < deadline, "job {id} did not finish");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    pub fn download(&self, id: &str) -> PathBuf {
        let bytes = reqwest::blocking::get(format!("{}/v1/jobs/{id}/recording", self.url))
            .unwrap()
            .bytes()
            .unwrap();
        let path = self.data.path().join(format!("{id}-download.mcap"));
        std::fs::write(&path, &bytes).unwrap();
        path
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// A free port on 127.0.0.1 (bound, then released) for a server that must come back on it.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Where [`serve_if_child`] finds its data directory and port.
const CHILD_DATA: &str = "SPH_E2E_CHILD_SPHD_DATA";
const CHILD_PORT: &str = "SPH_E2E_CHILD_SPHD_PORT";

/// A `sphd` in a child process, which a test can kill (SIGKILL) as a crash would: the test
/// binary itself run again with only its test `test_name`, whose body is [`serve_if_child`].
/// Killed when dropped.
#[derive(Debug)]
pub struct ChildSphd {
    process: std::process::Child,
    pub url: String,
}

impl ChildSphd {
    /// Starts it on `data` and 127.0.0.1:`port` and waits (at most 30 s) until it answers.
    pub fn spawn(test_name: &str, data: &std::path::Path, port: u16) -> ChildSphd {
        let process = std::process::Command::new(std::env::current_exe().unwrap())
            .args([test_name, "--exact", "--nocapture", "--test-threads=1"])
            .env(CHILD_DATA, data)
            .env(CHILD_PORT, port.to_string())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let mut child = ChildSphd {
            process,
            url: format!("http://127.0.0.1:{port}"),
        };
        let deadline = Instant::now() + Duration::from_secs(30);
        while reqwest::blocking::get(format!("{}/v1/health", child.url))
            .map(|r| r.status().as_u16())
            .ok()
            != Some(200)
        {
            if let Some(exit) = child.process.try_wait().unwrap() {
                panic!("the child sphd exited: {exit}");
            }
            assert!(Instant::now() < deadline, "the child sphd did not come up");
            std::thread::sleep(Duration::from_millis(20));
        }
        child
    }

    /// SIGKILL: no shutdown sequence, as in a crash; returns once the process is gone.
    pub fn kill(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        let _ = self.process.kill();
        let _ = self.process.wait();
    }
}

impl Drop for ChildSphd {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The body of the test that [`ChildSphd::spawn`] runs: in that child, serves on its data
/// directory and port until killed; in the test run itself, returns at once.
pub fn serve_if_child() {
    let (Ok(data), Ok(port)) = (std::env::var(CHILD_DATA), std::env::var(CHILD_PORT)) else {
        return;
    };
    let port: u16 = port.parse().unwrap();
    let mut config = sph_server::Config::with_data(std::path::Path::new(&data));
    config.threads = 1;
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async move {
        // The port of a killed predecessor may take a moment to be free again.
        let deadline = Instant::now() + Duration::from_secs(20);
        let listener = loop {
            match tokio::net::TcpListener::bind(("127.0.0.1", port)).await {
                Ok(listener) => break listener,
                Err(e) => {
                    assert!(Instant::now() < deadline, "cannot bind port {port}: {e}");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                }
            }
        };
        sph_server::serve_until(listener, config, std::future::pending::<()>())
            .await
            .unwrap();
    });
}

/// Reads a whole stream: every message until the server closes.
pub async fn read_all(url: &str, mut on: impl FnMut(&StreamMessage)) -> Vec<StreamMessage> {
    use futures_util::StreamExt;
    let (mut ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    let mut out = vec![];
    while let Some(msg) = ws.next().await {
        match msg.unwrap() {
            tokio_tungstenite::tungstenite::Message::Text(t) => {
                let m: StreamMessage = serde_json::from_str(t.as_str()).unwrap();
                on(&m);
                out.push(m);
            }
            tokio_tungstenite::tungstenite::Message::Close(frame) => {
                if let Some(f) = frame {
                    assert_eq!(u16::from(f.code), 1000, "abnormal close {f:?}");
                }
                break;
            }
            _ => {}
        }
    }
    out
}

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn preset(name: &str) -> String {
    std::fs::read_to_string(repo().join("cases").join(format!("{name}.json"))).unwrap()
}

/// The sod_1d preset with every spacing multiplied by `factor`.
pub fn sod_respaced(factor: f64) -> String {
    let mut c: serde_json::Value = serde_json::from_str(&preset("sod_1d")).unwrap();
    for b in c["particles"].as_array_mut().unwrap() {
        b["spacing"] = (b["spacing"].as_f64().unwrap() * factor).into();
    }
    c.to_string()
}
