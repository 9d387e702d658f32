//! The cluster tests' harness: a `nats-server -js` of their own on a free loopback port with a
//! temporary store (killed and restarted at will), and real `sphd --cluster` processes whose
//! logs are kept for the checks.
#![allow(dead_code)] // each test uses its own part of this

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use sph_proto::{JobInfo, JobStatus, NodeList};

/// The `nats-server` binary, or `None` (the test then skips, saying so) unless
/// `SPH_REQUIRE_NATS=1` (CI), when its absence fails the test.
pub fn nats_binary() -> Option<PathBuf> {
    let found = [
        "/usr/sbin/nats-server",
        "/usr/bin/nats-server",
        "/usr/local/bin/nats-server",
    ]
    .iter()
    .map(PathBuf::from)
    .find(|p| p.exists())
    .or_else(|| {
        let out = Command::new("sh")
            .args(["-c", "command -v nats-server"])
            .output()
            .ok()?;
        let path = String::from_utf8_lossy(&out.stdout).trim().to_string();
        (!path.is_empty()).then(|| PathBuf::from(path))
    });
    if found.is_none() {
        assert!(
            std::env::var("SPH_REQUIRE_NATS").is_err(),
            "SPH_REQUIRE_NATS is set but nats-server is not installed (apt-get install nats-server)"
        );
        eprintln!("skipped: nats-server is not installed (apt-get install nats-server)");
    }
    found
}

/// A free loopback port (bound, then released).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A NATS server with JetStream and file storage.
pub struct Nats {
    binary: PathBuf,
    pub port: u16,
    store: PathBuf,
    child: Option<Child>,
}

impl Nats {
    pub fn start(binary: PathBuf, store: &Path) -> Nats {
        let mut nats = Nats {
            binary,
            port: free_port(),
            store: store.to_path_buf(),
            child: None,
        };
        nats.restart();
        nats
    }

    pub fn url(&self) -> String {
        format!("nats://127.0.0.1:{}", self.port)
    }

    /// Starts it again on the same port and store (after [`Nats::kill`]).
    pub fn restart(&mut self) {
        let child = Command::new(&self.binary)
            .args([
                "-js",
                "-a",
                "127.0.0.1",
                "-p",
                &self.port.to_string(),
                "-sd",
            ])
            .arg(&self.store)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starting nats-server");
        self.child = Some(child);
        let deadline = Instant::now() + Duration::from_secs(10);
        while std::net::TcpStream::connect(("127.0.0.1", self.port)).is_err() {
            assert!(
                Instant::now() < deadline,
                "nats-server did not listen within 10 s"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// SIGKILL.
    pub fn kill(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

impl Drop for Nats {
    fn drop(&mut self) {
        self.kill();
    }
}

/// One `sphd --cluster` process.
pub struct Node {
    pub name: String,
    pub address: String,
    child: Option<Child>,
    log: Arc<Mutex<Vec<String>>>,
}

impl Node {
    /// Starts node `name` with one thread, one slot, a 3 s lease (unless `flags` give
    /// one) and a checkpoint every second, plus `flags`.
    pub fn start(nats: &Nats, name: &str, data: &Path, flags: &[&str]) -> Node {
        let lease: &[&str] = if flags.contains(&"--cluster-lease-seconds") {
            &[]
        } else {
            &["--cluster-lease-seconds", "3"]
        };
        let mut child = Command::new(env!("CARGO_BIN_EXE_sphd"))
            .args(["--bind", "127.0.0.1:0", "--threads", "1", "--max-jobs", "1"])
            .args(["--cluster", &nats.url(), "--node-name", name])
            .args(["--checkpoint-every", "1"])
            .args(lease)
            .args(flags)
            .arg("--data")
            .arg(data.join(name))
            .env("RUST_LOG", "info")
            .stdout(Stdio::piped())
            .spawn()
            .expect("starting sphd");
        let mut lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
        let address = loop {
            let line = lines
                .next()
                .unwrap_or_else(|| panic!("node {name} exited before it served"))
                .unwrap();
            if let Some(rest) = line.split("address=").nth(1) {
                break rest.split_whitespace().next().unwrap().to_string();
            }
        };
        let log = Arc::new(Mutex::new(Vec::new()));
        let kept = Arc::clone(&log);
        std::thread::spawn(move || {
            for line in lines.map_while(Result::ok) {
                kept.lock().unwrap().push(line);
            }
        });
        Node {
            name: name.to_string(),
            address,
            child: Some(child),
            log,
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.address)
    }

    pub fn ws(&self, path: &str) -> String {
        format!("ws://{}{path}", self.address)
    }

    fn signal(&self, signal: &str) {
        let pid = self.child.as_ref().expect("running").id().to_string();
        let ok = Command::new("kill").args([signal, &pid]).status().unwrap();
        assert!(ok.success(), "kill {signal} {pid}");
    }

    /// SIGKILL, and wait for it.
    pub fn kill(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }

    pub fn freeze(&self) {
        self.signal("-STOP");
    }

    pub fn thaw(&self) {
        self.signal("-CONT");
    }

    /// SIGTERM, and wait for its exit.
    pub fn terminate(&mut self) {
        self.signal("-TERM");
        if let Some(mut child) = self.child.take() {
            let _ = child.wait();
        }
    }

    /// Its log lines so far that contain every one of `needles`.
    pub fn log_lines(&self, needles: &[&str]) -> Vec<String> {
        self.log
            .lock()
            .unwrap()
            .iter()
            .filter(|l| needles.iter().all(|n| l.contains(n)))
            .cloned()
            .collect()
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        if let Some(child) = &self.child {
            // A frozen process must be thawed to die of SIGKILL promptly.
            let _ = Command::new("kill")
                .args(["-CONT", &child.id().to_string()])
                .status();
        }
        self.kill();
    }
}

/// A NATS server and nodes named `names`, each started with `flags`, in one temporary folder;
/// `None` (skipped, saying so) without `nats-server`.
pub struct Cluster {
    pub dir: tempfile::TempDir,
    pub nats: Nats,
    pub nodes: Vec<Node>,
}

impl Cluster {
    pub fn start(names: &[&str], flags: &[&str]) -> Option<Cluster> {
        let binary = nats_binary()?;
        let dir = tempfile::tempdir().unwrap();
        let nats = Nats::start(binary, &dir.path().join("nats"));
        let nodes = names
            .iter()
            .map(|n| Node::start(&nats, n, dir.path(), flags))
            .collect();
        Some(Cluster { dir, nats, nodes })
    }
}

pub async fn submit(http: &reqwest::Client, node: &Node, case: &str) -> JobInfo {
    let r = http
        .post(node.url("/v1/jobs"))
        .body(case.to_string())
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.status(),
        reqwest::StatusCode::ACCEPTED,
        "{}",
        r.text().await.unwrap()
    );
    r.json().await.unwrap()
}

pub async fn job(http: &reqwest::Client, node: &Node, id: &str) -> Option<JobInfo> {
    let r = http
        .get(node.url(&format!("/v1/jobs/{id}")))
        .send()
        .await
        .ok()?;
    if !r.status().is_success() {
        return None;
    }
    r.json().await.ok()
}

pub async fn nodes(http: &reqwest::Client, node: &Node) -> NodeList {
    http.get(node.url("/v1/nodes"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

/// Polls `node` until the job satisfies `done`, at most `timeout`.
pub async fn wait_for(
    http: &reqwest::Client,
    node: &Node,
    id: &str,
    timeout: Duration,
    done: impl Fn(&JobInfo) -> bool,
) -> JobInfo {
    let deadline = Instant::now() + timeout;
    loop {
        if let Some(info) = job(http, node, id).await {
            if done(&info) {
                return info;
            }
        }
        assert!(
            Instant::now() < deadline,
            "job {id} did not get there within {timeout:?}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

pub async fn wait_finished(
    http: &reqwest::Client,
    node: &Node,
    id: &str,
    timeout: Duration,
) -> JobInfo {
    wait_for(http, node, id, timeout, |j| j.status.is_terminal()).await
}

/// The name of the node running `id` now (from `GET /v1/nodes`).
pub async fn owner(http: &reqwest::Client, node: &Node, id: &str) -> Option<String> {
    nodes(http, node)
        .await
        .nodes
        .into_iter()
        .find(|n| n.running.iter().any(|r| r == id))
        .map(|n| n.id)
}

/// Downloads the job's recording through `node` into `dir`.
pub async fn download(http: &reqwest::Client, node: &Node, id: &str, dir: &Path) -> PathBuf {
    let r = http
        .get(node.url(&format!("/v1/jobs/{id}/recording")))
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.status(),
        reqwest::StatusCode::OK,
        "recording of {id} from {}",
        node.name
    );
    let path = dir.join(format!("{id}-{}.mcap", node.name));
    std::fs::write(&path, r.bytes().await.unwrap()).unwrap();
    path
}

pub fn succeeded(info: &JobInfo) -> bool {
    info.status == JobStatus::Succeeded
}
