//! Memory of `sphd` under heavy reads: its resident set (VmRSS, and the peak VmHWM, from
//! /proc) while 8 clients read `/diagnostics` of a finished 500k-step recording at once, and
//! while 50 WebSocket watchers that never read join a running job late.
//!
//! ```sh
//! cargo run --release -p sph-server --example read_memory -- [STEPS] [READERS] [WATCHERS] [JOB_STEPS]
//! ```
//!
//! The recording is written synthetically with the runner's `Recorder` (diagnostics only, as a
//! job's would be), the server runs in a child process (this binary, `serve DATA`) so that its
//! memory is measured alone; `SPHD_*` variables in the environment configure it.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use sph_proto::{DiagnosticsRecord, JobInfo, JobStatus, StatusRecord, Vec3};
use sph_runner::recorder::Recorder;

/// A 1D tube of 200 particles whose end is far: it runs until cancelled.
const LONG_CASE: &str = r#"{
  "name": "long_1d",
  "dimension": 1,
  "domain": { "min": [-0.5], "max": [0.5], "boundaries": ["wall"] },
  "particles": [
    { "box": { "min": [-0.5], "max": [0.0] }, "spacing": 0.004, "density": 1.0, "pressure": 1.0 },
    { "box": { "min": [0.0], "max": [0.5] }, "spacing": 0.0066666666666666666,
      "density": 0.6, "pressure": 0.5 }
  ],
  "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } } },
  "time": { "end": 1000.0, "max_steps": 10000000 },
  "output": { "frame_interval": 1000.0 }
}"#;

fn arg(n: usize, default: u64) -> u64 {
    std::env::args()
        .nth(n)
        .and_then(|a| a.parse().ok())
        .unwrap_or(default)
}

fn main() -> anyhow::Result<()> {
    if std::env::args().nth(1).as_deref() == Some("serve") {
        let data = std::env::args().nth(2).expect("serve DATA");
        return serve(Path::new(&data));
    }
    let steps = arg(1, 500_000);
    let readers = arg(2, 8) as usize;
    let watchers = arg(3, 50) as usize;
    let job_steps = arg(4, 100_000);
    let data = tempfile::tempdir()?;

    let started = Instant::now();
    let id = write_job(data.path(), steps)?;
    let file = data.path().join("jobs").join(&id).join("recording.mcap");
    println!(
        "recording: {steps} steps, {:.1} MB on disk, written in {:.1} s",
        std::fs::metadata(&file)?.len() as f64 / 1e6,
        started.elapsed().as_secs_f64()
    );

    let mut child = Command::new(std::env::current_exe()?)
        .arg("serve")
        .arg(data.path())
        .stdout(Stdio::piped())
        .spawn()?;
    let mut line = String::new();
    BufReader::new(child.stdout.take().expect("piped")).read_line(&mut line)?;
    let addr = line.trim().to_string();
    let pid = child.id();
    let runtime = tokio::runtime::Runtime::new()?;
    let result = runtime.block_on(measure(pid, &addr, &id, readers, watchers, job_steps));
    stop(&mut child);
    result
}

/// Runs sphd on `data` (one rayon thread), printing its address.
fn serve(data: &Path) -> anyhow::Result<()> {
    let mut config = sph_server::Config::with_data(data);
    config.threads = 1;
    let runtime = tokio::runtime::Runtime::new()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await?;
        println!("{}", listener.local_addr()?);
        sph_server::serve_until(listener, config, std::future::pending()).await
    })
}

fn stop(child: &mut Child) {
    let _ = child.kill();
    let _ = child.wait();
}

/// `(VmRSS, VmHWM)` of `pid` in MB.
fn memory(pid: u32) -> (f64, f64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
            .map_or(f64::NAN, |kb| kb / 1024.0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

async fn measure(
    pid: u32,
    addr: &str,
    id: &str,
    readers: usize,
    watchers: usize,
    job_steps: u64,
) -> anyhow::Result<()> {
    let http = reqwest::Client::new();
    let base = format!("http://{addr}");
    for _ in 0..500 {
        if http.get(format!("{base}/v1/health")).send().await.is_ok() {
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let (rss, _) = memory(pid);
    println!("sphd idle: VmRSS {rss:.0} MB");

    // Concurrent /diagnostics of the finished recording, each read to its end.
    let started = Instant::now();
    let sampler = tokio::spawn(async move {
        let mut peak: f64 = 0.0;
        loop {
            peak = peak.max(memory(pid).0);
            tokio::time::sleep(Duration::from_millis(20)).await;
            if peak.is_nan() {
                return peak;
            }
        }
    });
    let mut reads = Vec::new();
    for _ in 0..readers {
        let http = http.clone();
        let url = format!("{base}/v1/jobs/{id}/diagnostics");
        reads.push(tokio::spawn(async move {
            let mut r = http.get(url).send().await?;
            let status = r.status();
            let (mut bytes, mut lines) = (0u64, 0u64);
            while let Some(chunk) = r.chunk().await? {
                bytes += chunk.len() as u64;
                lines += chunk.iter().filter(|&&b| b == b'\n').count() as u64;
            }
            anyhow::Ok((status, bytes, lines))
        }));
    }
    for read in reads {
        let (status, bytes, lines) = read.await??;
        println!(
            "  /diagnostics: {status}, {lines} lines, {:.1} MB",
            bytes as f64 / 1e6
        );
    }
    let elapsed = started.elapsed().as_secs_f64();
    let sampled_peak = {
        sampler.abort();
        memory(pid).1
    };
    let (rss, hwm) = memory(pid);
    println!(
        "{readers} concurrent /diagnostics in {elapsed:.1} s: VmHWM {sampled_peak:.0} MB, VmRSS after {rss:.0} MB"
    );
    tokio::time::sleep(Duration::from_secs(2)).await;
    println!(
        "  2 s later: VmRSS {:.0} MB (VmHWM {hwm:.0} MB)",
        memory(pid).0
    );

    // A running job, and late watchers that never read.
    let r = http
        .post(format!("{base}/v1/jobs"))
        .body(LONG_CASE)
        .send()
        .await?;
    anyhow::ensure!(r.status().is_success(), "submit: {}", r.text().await?);
    let job: JobInfo = r.json().await?;
    let deadline = Instant::now() + Duration::from_secs(300);
    let mut info = job.clone();
    while info.step < job_steps && Instant::now() < deadline {
        tokio::time::sleep(Duration::from_millis(200)).await;
        info = http
            .get(format!("{base}/v1/jobs/{}", job.id))
            .send()
            .await?
            .json()
            .await?;
    }
    let (rss, _) = memory(pid);
    println!("running job at step {}: VmRSS {rss:.0} MB", info.step);
    let url = format!("ws://{addr}/v1/jobs/{}/stream", job.id);
    let mut sockets = Vec::new();
    let mut refused = 0;
    for _ in 0..watchers {
        match tokio_tungstenite::connect_async(&url).await {
            Ok((socket, _)) => sockets.push(socket),
            Err(_) => refused += 1,
        }
    }
    let mut peak: f64 = 0.0;
    for _ in 0..50 {
        tokio::time::sleep(Duration::from_millis(100)).await;
        peak = peak.max(memory(pid).0);
    }
    let info: JobInfo = http
        .get(format!("{base}/v1/jobs/{}", job.id))
        .send()
        .await?
        .json()
        .await?;
    println!(
        "{} watchers connected ({refused} refused), none reading, for 5 s: VmRSS peak {peak:.0} MB, now {:.0} MB (job at step {})",
        sockets.len(),
        memory(pid).0,
        info.step
    );
    drop(sockets);
    let _ = http
        .post(format!("{base}/v1/jobs/{}/cancel", job.id))
        .send()
        .await;
    Ok(())
}

/// A finished job of `steps + 1` diagnostics in `data`, as a server would have left it.
fn write_job(data: &Path, steps: u64) -> anyhow::Result<String> {
    let id = sph_server::ids::new_id();
    let dir = data.join("jobs").join(&id);
    let mut recorder = Recorder::create(&dir.join("recording.mcap"), LONG_CASE)?;
    let status = |status, step: u64| StatusRecord {
        status,
        step,
        t: step as f64 * 1e-4,
        error: None,
    };
    recorder.status(&status(JobStatus::Running, 0))?;
    for step in 0..=steps {
        // Values that vary like a run's, so the chunks compress as a run's do.
        let x = step as f64;
        recorder.diagnostics(&DiagnosticsRecord {
            step,
            t: x * 1e-4,
            dt: 1e-4 * (1.0 + 1e-3 * (x * 0.01).sin()),
            kinetic_energy: 0.1 + 1e-3 * (x * 1e-3).sin(),
            internal_energy: 1.8 - 1e-3 * (x * 1e-3).sin(),
            potential_energy: 0.0,
            total_energy: 1.9 + 1e-9 * x.sqrt(),
            momentum: Vec3 {
                x: 1e-2 * (x * 2e-4).cos(),
                y: 0.0,
                z: 0.0,
            },
            angular_momentum: Vec3::default(),
            mass: 0.8,
            mean_neighbours: 5.0 + 1e-3 * (x * 0.1).cos(),
            max_neighbours: 6,
        })?;
    }
    recorder.status(&status(JobStatus::Succeeded, steps))?;
    recorder.finish()?;
    let t = steps as f64 * 1e-4;
    let info = JobInfo {
        id: id.clone(),
        name: "synthetic".into(),
        status: JobStatus::Succeeded,
        step: steps,
        t,
        t_end: t,
        particles: 200,
        created: "2026-01-01T00:00:00Z".into(),
        started: Some("2026-01-01T00:00:01Z".into()),
        finished: Some("2026-01-01T00:00:02Z".into()),
        error: None,
        resumed: Vec::new(),
        checkpoint: None,
    };
    std::fs::write(dir.join("status.json"), serde_json::to_vec(&info)?)?;
    Ok(id)
}
