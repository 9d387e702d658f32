//! The cluster's benchmark (issue 14, "Scale"), against its own `nats-server -js` and the
//! release `sphd`, every node `--threads 1 --max-jobs 1`:
//! 1. throughput: a batch of small dam breaks submitted to one node, on 1 node and on 2 nodes,
//!    in jobs per minute (wall time from the first submission until a poll of `GET /v1/jobs`
//!    sees the last one succeeded);
//! 2. the overhead of cluster mode: one dam_break_2d on a standalone sphd and on one cluster
//!    node, runs alternating, median wall time from submission to `succeeded`;
//! 3. NATS's traffic per job step, from its monitoring endpoint's `/varz`, less what an idle
//!    node (heartbeats, claim polls) and the benchmark's own polls cost meanwhile.
//!
//! `cargo bench -p sph-server --bench cluster [-- --jobs N --runs N]` (docs/performance.md).

mod api;
mod processes;

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use reqwest::blocking::Client;

use api::{seconds_between, Varz};
use processes::{Nats, Sphd};

/// The batch's jobs: the dam break cut short at this time (about 830 steps).
const BATCH_END: f64 = 0.15;
/// How often a batch, or a job whose wall time is measured, is polled.
const POLL: Duration = Duration::from_millis(100);
/// How often the job whose traffic is measured is polled (each poll is NATS traffic too).
const TRAFFIC_POLL: Duration = Duration::from_secs(1);
/// How long the idle traffic is measured for.
const IDLE: Duration = Duration::from_secs(10);

#[derive(Debug)]
struct Options {
    jobs: usize,
    runs: usize,
}

fn options() -> anyhow::Result<Options> {
    let mut options = Options { jobs: 20, runs: 3 };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut count = |name: &str| -> anyhow::Result<usize> {
            let value = args
                .next()
                .with_context(|| format!("{name} needs a count"))?;
            match value.parse() {
                Ok(n) if n > 0 => Ok(n),
                _ => bail!("{name} must be a positive count, not {value:?}"),
            }
        };
        match arg.as_str() {
            "--jobs" => options.jobs = count("--jobs")?,
            "--runs" => options.runs = count("--runs")?,
            "--bench" => {} // cargo bench passes it
            other => bail!("unknown argument {other:?} (usage: [--jobs N] [--runs N])"),
        }
    }
    Ok(options)
}

/// `cases/dam_break_2d.json`, renamed, cut short at `end` if given and with the artificial
/// viscosity's α set to `alpha` if given.
fn dam_break(name: &str, end: Option<f64>, alpha: Option<f64>) -> anyhow::Result<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases/dam_break_2d.json");
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let mut case: serde_json::Value = serde_json::from_str(&text)?;
    case["name"] = name.into();
    if let Some(end) = end {
        case["time"]["end"] = end.into();
    }
    if let Some(alpha) = alpha {
        case["physics"]["viscosity"]["monaghan1992"]["alpha"] = alpha.into();
    }
    Ok(case.to_string())
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

fn load_average() -> String {
    let text = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    text.split_whitespace()
        .take(3)
        .collect::<Vec<_>>()
        .join(" ")
}

/// One batch on `nodes` nodes.
#[derive(Debug)]
struct Throughput {
    nodes: usize,
    /// First submission to the poll that saw the last job succeeded.
    wall: f64,
    /// First submission to the latest `finished` of the records (no poll in it).
    wall_records: f64,
    /// Each job's run, `started` to `finished`, median.
    run: f64,
    steps: u64,
    /// How many jobs each node was seen running.
    per_node: Vec<(String, usize)>,
    stalled: usize,
}

fn jobs_per_minute(jobs: usize, wall: f64) -> f64 {
    jobs as f64 * 60.0 / wall
}

fn unix_now() -> f64 {
    let since = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH);
    since.map_or(0.0, |d| d.as_secs_f64())
}

fn throughput(
    dir: &Path,
    http: &Client,
    nodes: usize,
    cases: &[String],
) -> anyhow::Result<Throughput> {
    let dir = dir.join(format!("batch-{nodes}"));
    std::fs::create_dir_all(&dir)?;
    let nats = Nats::start(&dir, http)?;
    let mut servers = (1..=nodes)
        .map(|k| Sphd::node(&dir, &format!("n{k}"), &nats))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = servers[0].url.clone();
    let (start, start_unix) = (Instant::now(), unix_now());
    let submitted: anyhow::Result<Vec<String>> = cases
        .iter()
        .map(|case| Ok(api::submit(http, &first, case)?.id))
        .collect();
    let ids = with_logs(submitted, &mut servers, &nats)?;
    let polled = api::wait_batch(http, &first, &ids, POLL, true);
    let batch = with_logs(polled, &mut servers, &nats)?;
    let mut runs = Vec::with_capacity(batch.jobs.len());
    let mut last_finished = f64::MIN;
    for job in &batch.jobs {
        let finished = job
            .finished
            .as_deref()
            .context("a finished job without `finished`")?;
        let started = job
            .started
            .as_deref()
            .context("a finished job without `started`")?;
        runs.push(seconds_between(started, finished)?);
        last_finished = last_finished.max(api::unix_seconds(finished)?);
    }
    let mut per_node: Vec<(String, usize)> = (1..=nodes).map(|k| (format!("n{k}"), 0)).collect();
    for ran in batch.ran_on.values() {
        for (name, count) in &mut per_node {
            *count += usize::from(ran.contains(name));
        }
    }
    Ok(Throughput {
        nodes,
        wall: batch.done.duration_since(start).as_secs_f64(),
        wall_records: last_finished - start_unix,
        run: median(&runs),
        steps: batch.jobs.first().map_or(0, |j| j.step),
        per_node,
        stalled: batch.stalled,
    })
}

/// On an error, which processes have exited and the tails of their logs, with it.
fn with_logs<T>(result: anyhow::Result<T>, servers: &mut [Sphd], nats: &Nats) -> anyhow::Result<T> {
    result.map_err(|e| {
        let mut logs = String::new();
        for server in servers.iter_mut() {
            if let Err(exited) = server.check_alive() {
                logs += &format!("\n{exited:#}");
            }
        }
        for log in servers.iter().map(Sphd::log).chain([nats.log()]) {
            logs += &format!("\n--- {} ---\n{}", log.display(), processes::tail(log));
        }
        e.context(format!("the processes' logs:{logs}"))
    })
}

/// One job's times on one server.
#[derive(Debug, Default)]
struct Times {
    /// Submission to a poll seeing it succeeded.
    wall: Vec<f64>,
    /// `started` to `finished` of its record.
    run: Vec<f64>,
    /// `created` to `started`: queued and claimed.
    wait: Vec<f64>,
    /// CPU seconds the server used from submission to `succeeded` (steadier than wall time
    /// on a shared machine).
    cpu: Vec<f64>,
    steps: u64,
    stalled: usize,
}

fn time_one(http: &Client, sphd: &Sphd, case: &str, times: &mut Times) -> anyhow::Result<()> {
    let server = &sphd.url;
    let (start, cpu) = (Instant::now(), sphd.cpu_seconds()?);
    let id = api::submit(http, server, case)?.id;
    let polled = api::wait_job(http, server, &id, POLL)?;
    times.cpu.push(sphd.cpu_seconds()? - cpu);
    let job = &polled.jobs[0];
    times
        .wall
        .push(polled.done.duration_since(start).as_secs_f64());
    let started = job
        .started
        .as_deref()
        .context("a finished job without `started`")?;
    let finished = job
        .finished
        .as_deref()
        .context("a finished job without `finished`")?;
    times.run.push(seconds_between(started, finished)?);
    times.wait.push(seconds_between(&job.created, started)?);
    times.steps = job.step;
    times.stalled += polled.stalled;
    Ok(())
}

/// NATS's counters over the measured job and over an idle spell, per second.
#[derive(Debug)]
struct Traffic {
    steps: u64,
    wall: f64,
    job: [f64; 4],
    idle_per_second: [f64; 4],
    /// Per stream: messages appended and the change of its stored bytes over the job.
    streams: Vec<(String, u64, i64)>,
}

impl Traffic {
    fn per_step(&self) -> [f64; 4] {
        std::array::from_fn(|k| {
            (self.job[k] - self.idle_per_second[k] * self.wall) / self.steps as f64
        })
    }
}

/// Standalone against one node, runs alternating; then the traffic of one more job on the node.
fn overhead_and_traffic(
    dir: &Path,
    http: &Client,
    runs: usize,
) -> anyhow::Result<(Times, Times, Traffic)> {
    let case = dam_break("dam_break_2d", None, None)?;
    let dir = dir.join("overhead");
    std::fs::create_dir_all(&dir)?;
    let nats = Nats::start(&dir, http)?;
    // [standalone, node]
    let mut servers = vec![
        Sphd::standalone(&dir, "standalone")?,
        Sphd::node(&dir, "n1", &nats)?,
    ];
    let (mut alone, mut clustered) = (Times::default(), Times::default());
    for _ in 0..runs {
        let result = time_one(http, &servers[0], &case, &mut alone);
        with_logs(result, &mut servers, &nats)?;
        let result = time_one(http, &servers[1], &case, &mut clustered);
        with_logs(result, &mut servers, &nats)?;
    }
    // The standalone server is no part of the traffic.
    drop(servers.remove(0));
    let result = traffic(http, &servers[0], &nats, &case);
    let traffic = with_logs(result, &mut servers, &nats)?;
    Ok((alone, clustered, traffic))
}

fn traffic(http: &Client, node: &Sphd, nats: &Nats, case: &str) -> anyhow::Result<Traffic> {
    // Idle: the node's heartbeats and claim polls, and this benchmark's polls of a finished job.
    let idle_case = dam_break("idle", Some(0.001), None)?;
    let finished = api::submit(http, &node.url, &idle_case)?.id;
    api::wait_job(http, &node.url, &finished, POLL)?;
    let before = Varz::read(http, &nats.monitor)?;
    let start = Instant::now();
    while start.elapsed() < IDLE {
        api::wait_job(http, &node.url, &finished, TRAFFIC_POLL)?;
        std::thread::sleep(TRAFFIC_POLL);
    }
    let idle_seconds = start.elapsed().as_secs_f64();
    let idle = Varz::read(http, &nats.monitor)?.since(&before);
    let (before, streams_before) = (
        Varz::read(http, &nats.monitor)?,
        api::streams(http, &nats.monitor)?,
    );
    let start = Instant::now();
    let id = api::submit(http, &node.url, case)?.id;
    let polled = api::wait_job(http, &node.url, &id, TRAFFIC_POLL)?;
    let job_traffic = Varz::read(http, &nats.monitor)?.since(&before);
    let streams = api::streams(http, &nats.monitor)?
        .into_iter()
        .map(|(name, (last, bytes))| {
            let (last_before, bytes_before) = streams_before.get(&name).copied().unwrap_or((0, 0));
            let appended = last.saturating_sub(last_before);
            (name, appended, bytes as i64 - bytes_before as i64)
        })
        .collect();
    Ok(Traffic {
        steps: polled.jobs[0].step,
        wall: polled.done.duration_since(start).as_secs_f64(),
        job: job_traffic,
        idle_per_second: idle.map(|v| v / idle_seconds),
        streams,
    })
}

fn nats_version() -> String {
    let out = std::process::Command::new("nats-server")
        .arg("--version")
        .output();
    out.map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|e| format!("nats-server not runnable: {e}"))
}

fn main() -> anyhow::Result<()> {
    let options = options()?;
    let http = Client::builder().timeout(Duration::from_secs(60)).build()?;
    let dir = tempfile::Builder::new()
        .prefix("sph-cluster-bench")
        .tempdir()?;
    println!(
        "cluster benchmark: {}, sphd {}, every node --threads 1 --max-jobs 1; load average {}",
        nats_version(),
        env!("CARGO_BIN_EXE_sphd"),
        load_average()
    );

    let cases = (0..options.jobs)
        .map(|k| {
            let alpha = 0.1 + 0.002 * k as f64;
            dam_break(&format!("batch_{k:02}"), Some(BATCH_END), Some(alpha))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let one = throughput(dir.path(), &http, 1, &cases)?;
    let two = throughput(dir.path(), &http, 2, &cases)?;
    print_throughput(options.jobs, &one, &two);

    let (alone, clustered, traffic) = overhead_and_traffic(dir.path(), &http, options.runs)?;
    print_overhead(&alone, &clustered);
    print_traffic(&traffic);
    println!("\nload average at the end: {}", load_average());
    Ok(())
}

fn print_throughput(jobs: usize, one: &Throughput, two: &Throughput) {
    println!(
        "\n1. Throughput: {jobs} dam_break_2d jobs to t = {BATCH_END} ({} steps, α varied), \
         all submitted to n1; wall = first submission to the last `succeeded` (polled every {} ms)",
        one.steps,
        POLL.as_millis()
    );
    println!("| nodes × threads | wall (s) | jobs/min | wall by the records (s) | jobs/min | job run, median (s) | jobs seen per node | stalled polls |");
    println!("|---|---|---|---|---|---|---|---|");
    for t in [one, two] {
        let per_node: Vec<String> = t.per_node.iter().map(|(n, c)| format!("{n} {c}")).collect();
        println!(
            "| {} × 1 | {:.2} | {:.1} | {:.2} | {:.1} | {:.2} | {} | {} |",
            t.nodes,
            t.wall,
            jobs_per_minute(jobs, t.wall),
            t.wall_records,
            jobs_per_minute(jobs, t.wall_records),
            t.run,
            per_node.join(", "),
            t.stalled
        );
    }
    println!(
        "ratio 2 nodes / 1 node: {:.2}× (bar ≥ 1.8×); by the records {:.2}×",
        one.wall / two.wall,
        one.wall_records / two.wall_records
    );
}

fn print_overhead(alone: &Times, clustered: &Times) {
    println!(
        "\n2. Overhead: one dam_break_2d ({} steps), {} runs each, alternating",
        alone.steps,
        alone.wall.len()
    );
    println!("| mode | submit → succeeded (s), each run | median | started → finished, median | created → started, median | sphd CPU (s), median | stalled polls |");
    println!("|---|---|---|---|---|---|---|");
    for (mode, t) in [("standalone", alone), ("cluster node", clustered)] {
        let each: Vec<String> = t.wall.iter().map(|w| format!("{w:.2}")).collect();
        println!(
            "| {mode} | {} | {:.2} | {:.2} | {:.3} | {:.2} | {} |",
            each.join(", "),
            median(&t.wall),
            median(&t.run),
            median(&t.wait),
            median(&t.cpu),
            t.stalled
        );
    }
    let overhead =
        |f: fn(&Times) -> &Vec<f64>| 100.0 * (median(f(clustered)) / median(f(alone)) - 1.0);
    println!(
        "overhead of cluster mode: {:+.1} % submit → succeeded (bar ≤ 5 %), {:+.1} % started → finished, {:+.1} % CPU",
        overhead(|t| &t.wall),
        overhead(|t| &t.run),
        overhead(|t| &t.cpu)
    );
}

fn print_traffic(t: &Traffic) {
    println!(
        "\n3. NATS traffic (/varz) of one dam_break_2d on one node: {} steps in {:.2} s; idle \
         measured over {} s (heartbeats, claim polls, one status poll a second)",
        t.steps,
        t.wall,
        IDLE.as_secs()
    );
    println!("| | in msgs | in bytes | out msgs | out bytes |");
    println!("|---|---|---|---|---|");
    let row = |label: &str, v: [f64; 4], digits: usize| {
        println!(
            "| {label} | {:.digits$} | {:.digits$} | {:.digits$} | {:.digits$} |",
            v[0], v[1], v[2], v[3]
        );
    };
    row("the job, whole", t.job, 0);
    row("idle, per second", t.idle_per_second, 1);
    row("per step, less idle", t.per_step(), 2);
    println!("| stream | messages appended during the job | per step | stored bytes, change |");
    println!("|---|---|---|---|");
    for (name, appended, bytes) in &t.streams {
        let per_step = *appended as f64 / t.steps as f64;
        println!("| {name} | {appended} | {per_step:.3} | {bytes:+} |");
    }
}
