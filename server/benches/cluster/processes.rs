//! The processes a measurement runs: its own `nats-server -js` and `sphd` nodes (the release
//! binary), each logging to a file of the benchmark's temporary directory and killed when
//! dropped.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};

/// How long a process may take to start listening.
const START_TIMEOUT: Duration = Duration::from_secs(60);

/// A free loopback port (bound, read and released: the process started next takes it).
pub fn free_port() -> anyhow::Result<u16> {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").context("finding a free port")?;
    Ok(listener.local_addr()?.port())
}

/// A child process killed (and reaped) when dropped, with the file it logs to.
#[derive(Debug)]
struct Process {
    child: Child,
    log: PathBuf,
}

impl Process {
    fn spawn(mut command: Command, log: PathBuf) -> anyhow::Result<Process> {
        let out = File::create(&log).with_context(|| format!("creating {}", log.display()))?;
        let child = command
            .stdout(out.try_clone()?)
            .stderr(out)
            .stdin(Stdio::null())
            .spawn()
            .with_context(|| format!("starting {command:?}"))?;
        Ok(Process { child, log })
    }

    /// Fails if the process has exited (with its log's tail).
    fn check_alive(&mut self) -> anyhow::Result<()> {
        if let Some(status) = self.child.try_wait()? {
            bail!(
                "{} exited ({status}):\n{}",
                self.log.display(),
                tail(&self.log)
            );
        }
        Ok(())
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `getconf CLK_TCK`: the unit of `/proc/PID/stat`'s times (100 on Linux unless told).
fn clock_ticks_per_second() -> f64 {
    let out = Command::new("getconf").arg("CLK_TCK").output();
    let text = out.map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    text.ok().and_then(|t| t.parse().ok()).unwrap_or(100.0)
}

/// The last lines of a log file, for an error message.
pub fn tail(log: &Path) -> String {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(30)..].join("\n")
}

/// `nats-server -js` on free loopback ports, with its store in `dir`.
#[derive(Debug)]
pub struct Nats {
    process: Process,
    /// `nats://127.0.0.1:PORT`.
    pub url: String,
    /// The monitoring endpoint, `http://127.0.0.1:PORT`.
    pub monitor: String,
}

impl Nats {
    pub fn start(dir: &Path, http: &reqwest::blocking::Client) -> anyhow::Result<Nats> {
        let (port, monitor_port) = (free_port()?, free_port()?);
        let store = dir.join("nats-store");
        std::fs::create_dir_all(&store)?;
        let mut command = Command::new("nats-server");
        command
            .args(["-js", "-a", "127.0.0.1", "-p", &port.to_string()])
            .args(["-m", &monitor_port.to_string()])
            .arg("-sd")
            .arg(&store);
        let mut process = Process::spawn(command, dir.join("nats.log"))
            .context("is nats-server installed (apt-get install nats-server)?")?;
        let monitor = format!("http://127.0.0.1:{monitor_port}");
        let deadline = Instant::now() + START_TIMEOUT;
        // JetStream is ready once /healthz says so.
        loop {
            process.check_alive()?;
            let healthy = http
                .get(format!("{monitor}/healthz"))
                .send()
                .is_ok_and(|r| r.status().is_success());
            if healthy {
                break;
            }
            if Instant::now() > deadline {
                bail!("nats-server not healthy:\n{}", tail(&process.log));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        Ok(Nats {
            process,
            url: format!("nats://127.0.0.1:{port}"),
            monitor,
        })
    }

    pub fn log(&self) -> &Path {
        &self.process.log
    }
}

/// One `sphd` (release build) on a free port: `--threads 1 --max-jobs 1`.
#[derive(Debug)]
pub struct Sphd {
    process: Process,
    /// `http://ADDRESS`.
    pub url: String,
}

impl Sphd {
    /// A standalone server with its data in `dir/name`.
    pub fn standalone(dir: &Path, name: &str) -> anyhow::Result<Sphd> {
        Sphd::start(dir, name, &[])
    }

    /// A node of the cluster on `nats`, named `name`, with its data in `dir/name`.
    pub fn node(dir: &Path, name: &str, nats: &Nats) -> anyhow::Result<Sphd> {
        Sphd::start(dir, name, &["--cluster", &nats.url, "--node-name", name])
    }

    fn start(dir: &Path, name: &str, flags: &[&str]) -> anyhow::Result<Sphd> {
        let data = dir.join(name);
        let mut command = Command::new(env!("CARGO_BIN_EXE_sphd"));
        command
            .args(["--bind", "127.0.0.1:0", "--threads", "1", "--max-jobs", "1"])
            .args(flags)
            .arg("--data")
            .arg(&data)
            // RUST_LOG, if set, passes through (async_nats=debug shows the NATS side).
            .env(
                "RUST_LOG",
                std::env::var("RUST_LOG").unwrap_or_else(|_| "info".into()),
            );
        let log = dir.join(format!("{name}.log"));
        let mut process = Process::spawn(command, log)?;
        // sphd logs `sphd serving address=…` once it listens (and, as a node, has joined).
        let deadline = Instant::now() + START_TIMEOUT;
        let address = loop {
            process.check_alive()?;
            let text = std::fs::read_to_string(&process.log).unwrap_or_default();
            let address = text
                .lines()
                .filter(|l| l.contains("sphd serving"))
                .find_map(|l| l.split("address=").nth(1))
                .and_then(|rest| rest.split_whitespace().next());
            if let Some(address) = address {
                break address.to_string();
            }
            if Instant::now() > deadline {
                bail!("{name} did not start:\n{}", tail(&process.log));
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        Ok(Sphd {
            process,
            url: format!("http://{address}"),
        })
    }

    pub fn log(&self) -> &Path {
        &self.process.log
    }

    /// Fails if the server has exited.
    pub fn check_alive(&mut self) -> anyhow::Result<()> {
        self.process.check_alive()
    }

    /// CPU seconds (user + system) the server has used so far, from `/proc/PID/stat`.
    pub fn cpu_seconds(&self) -> anyhow::Result<f64> {
        let pid = self.process.child.id();
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat"))?;
        // Fields after the command's closing parenthesis: state is the 3rd field, utime the
        // 14th and stime the 15th.
        let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
        let fields: Vec<&str> = rest.split_whitespace().collect();
        let ticks = |k: usize| -> anyhow::Result<f64> {
            let field = fields.get(k).context("a short /proc/PID/stat")?;
            Ok(field.parse::<f64>()?)
        };
        Ok((ticks(11)? + ticks(12)?) / clock_ticks_per_second())
    }
}
