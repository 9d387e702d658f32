//! The benchmark's side of the API: submitting cases, waiting for jobs by polling, reading
//! the nodes and NATS's counters.

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use reqwest::blocking::Client;
use sph_proto::{JobInfo, JobList, JobStatus, NodeList};

/// The longest a batch or a job may take before the benchmark gives up.
const WAIT_TIMEOUT: Duration = Duration::from_secs(900);
/// A poll unanswered for this long is given up and counted as stalled.
pub const POLL_TIMEOUT: Duration = Duration::from_secs(3);
/// Jobs whose records have not changed for this long are stuck: the benchmark stops.
const STUCK: Duration = Duration::from_secs(60);

/// Watches that the jobs' records keep changing (a step, a status).
#[derive(Debug)]
struct Progress {
    last: Vec<(JobStatus, u64)>,
    since: Instant,
}

impl Progress {
    fn new() -> Progress {
        Progress {
            last: Vec::new(),
            since: Instant::now(),
        }
    }

    /// Fails once `jobs` have looked the same for [`STUCK`].
    fn check(&mut self, jobs: &[&JobInfo]) -> anyhow::Result<()> {
        let now: Vec<(JobStatus, u64)> = jobs.iter().map(|j| (j.status, j.step)).collect();
        if now != self.last {
            self.last = now;
            self.since = Instant::now();
        } else if self.since.elapsed() > STUCK {
            let unfinished: Vec<String> = jobs
                .iter()
                .filter(|j| j.status != JobStatus::Succeeded)
                .map(|j| {
                    format!(
                        "{} ({}) {} at step {}",
                        j.id,
                        j.name,
                        j.status.as_str(),
                        j.step
                    )
                })
                .collect();
            bail!(
                "no job's record changed for {STUCK:?}; unfinished: {}",
                unfinished.join(", ")
            );
        }
        Ok(())
    }
}

/// `POST /v1/jobs`: the queued job.
pub fn submit(http: &Client, server: &str, case: &str) -> anyhow::Result<JobInfo> {
    let response = http
        .post(format!("{server}/v1/jobs"))
        .body(case.to_string())
        .send()
        .with_context(|| format!("submitting to {server}"))?;
    let status = response.status();
    let body = response.text()?;
    if status != reqwest::StatusCode::ACCEPTED {
        bail!("{server} refused the job ({status}): {body}");
    }
    serde_json::from_str(&body).context("reading the queued job")
}

fn get_json<T: serde::de::DeserializeOwned>(http: &Client, url: &str) -> anyhow::Result<T> {
    let response = http.get(url).send().with_context(|| format!("GET {url}"))?;
    read_json(url, response)
}

fn read_json<T: serde::de::DeserializeOwned>(
    url: &str,
    response: reqwest::blocking::Response,
) -> anyhow::Result<T> {
    let status = response.status();
    let body = response.text()?;
    if !status.is_success() {
        bail!("GET {url}: {status}: {body}");
    }
    serde_json::from_str(&body).with_context(|| format!("reading GET {url}"))
}

/// A poll: `None` if no answer came within [`POLL_TIMEOUT`] (the poll is counted as stalled
/// and tried again), an error for anything else.
fn poll_json<T: serde::de::DeserializeOwned>(
    http: &Client,
    url: &str,
) -> anyhow::Result<Option<T>> {
    match http.get(url).timeout(POLL_TIMEOUT).send() {
        Ok(response) => read_json(url, response).map(Some),
        Err(e) if e.is_timeout() => Ok(None),
        Err(e) => Err(e).with_context(|| format!("GET {url}")),
    }
}

/// A job that ended otherwise than `succeeded` stops the benchmark.
fn check_not_failed(job: &JobInfo) -> anyhow::Result<()> {
    if job.status.is_terminal() && job.status != JobStatus::Succeeded {
        bail!(
            "job {} ({}) ended {}: {}",
            job.id,
            job.name,
            job.status.as_str(),
            job.error.as_deref().unwrap_or("no error given")
        );
    }
    Ok(())
}

/// What polling saw.
#[derive(Debug)]
pub struct Polled {
    /// When a poll first saw every job `succeeded`.
    pub done: Instant,
    /// The jobs as they finished.
    pub jobs: Vec<JobInfo>,
    /// Which nodes were seen running each job (from `GET /v1/nodes`, when asked for).
    pub ran_on: BTreeMap<String, BTreeSet<String>>,
    /// Polls left unanswered for [`POLL_TIMEOUT`].
    pub stalled: usize,
}

/// Polls `GET /v1/jobs` (and, with `nodes`, `GET /v1/nodes`) every `every` until each of
/// `ids` has succeeded.
pub fn wait_batch(
    http: &Client,
    server: &str,
    ids: &[String],
    every: Duration,
    nodes: bool,
) -> anyhow::Result<Polled> {
    let deadline = Instant::now() + WAIT_TIMEOUT;
    let mut ran_on: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stalled = 0;
    let mut progress = Progress::new();
    loop {
        let list: Option<JobList> = poll_json(http, &format!("{server}/v1/jobs?limit=1000"))?;
        let now = Instant::now();
        if nodes {
            match poll_json::<NodeList>(http, &format!("{server}/v1/nodes"))? {
                Some(list) => {
                    for node in list.nodes {
                        for id in node.running {
                            ran_on.entry(id).or_default().insert(node.id.clone());
                        }
                    }
                }
                None => stalled += 1,
            }
        }
        let Some(list) = list else {
            stalled += 1;
            continue;
        };
        let mine: Vec<&JobInfo> = list.jobs.iter().filter(|j| ids.contains(&j.id)).collect();
        progress.check(&mine)?;
        let mut jobs = Vec::with_capacity(ids.len());
        for job in mine {
            check_not_failed(job)?;
            if job.status == JobStatus::Succeeded {
                jobs.push(job.clone());
            }
        }
        if jobs.len() == ids.len() {
            return Ok(Polled {
                done: now,
                jobs,
                ran_on,
                stalled,
            });
        }
        if now > deadline {
            bail!(
                "{} of {} jobs succeeded in {WAIT_TIMEOUT:?}",
                jobs.len(),
                ids.len()
            );
        }
        std::thread::sleep(every);
    }
}

/// Polls `GET /v1/jobs/{id}` every `every` until it has succeeded.
pub fn wait_job(http: &Client, server: &str, id: &str, every: Duration) -> anyhow::Result<Polled> {
    let deadline = Instant::now() + WAIT_TIMEOUT;
    let mut stalled = 0;
    let mut progress = Progress::new();
    loop {
        let job: Option<JobInfo> = poll_json(http, &format!("{server}/v1/jobs/{id}"))?;
        let now = Instant::now();
        let Some(job) = job else {
            stalled += 1;
            continue;
        };
        check_not_failed(&job)?;
        progress.check(&[&job])?;
        if job.status == JobStatus::Succeeded {
            return Ok(Polled {
                done: now,
                jobs: vec![job],
                ran_on: BTreeMap::new(),
                stalled,
            });
        }
        if now > deadline {
            bail!(
                "job {id} still {} after {WAIT_TIMEOUT:?}",
                job.status.as_str()
            );
        }
        std::thread::sleep(every);
    }
}

/// NATS's message and byte counters (`/varz` of its monitoring endpoint).
#[derive(Debug, Clone, Copy, serde::Deserialize)]
pub struct Varz {
    pub in_msgs: u64,
    pub in_bytes: u64,
    pub out_msgs: u64,
    pub out_bytes: u64,
}

impl Varz {
    pub fn read(http: &Client, monitor: &str) -> anyhow::Result<Varz> {
        get_json(http, &format!("{monitor}/varz"))
    }

    /// The counts from `earlier` to `self`.
    pub fn since(&self, earlier: &Varz) -> [f64; 4] {
        [
            self.in_msgs.saturating_sub(earlier.in_msgs) as f64,
            self.in_bytes.saturating_sub(earlier.in_bytes) as f64,
            self.out_msgs.saturating_sub(earlier.out_msgs) as f64,
            self.out_bytes.saturating_sub(earlier.out_bytes) as f64,
        ]
    }
}

/// Each JetStream stream's last sequence and stored bytes (`/jsz?streams=true`).
pub fn streams(http: &Client, monitor: &str) -> anyhow::Result<BTreeMap<String, (u64, u64)>> {
    let jsz: serde_json::Value = get_json(http, &format!("{monitor}/jsz?streams=true"))?;
    let mut streams = BTreeMap::new();
    let accounts = jsz["account_details"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    for stream in accounts
        .iter()
        .flat_map(|a| a["stream_detail"].as_array().cloned().unwrap_or_default())
    {
        let name = stream["name"].as_str().unwrap_or("?").to_string();
        let state = &stream["state"];
        let (last, bytes) = (state["last_seq"].as_u64(), state["bytes"].as_u64());
        streams.insert(name, (last.unwrap_or(0), bytes.unwrap_or(0)));
    }
    Ok(streams)
}

/// Seconds from `from` to `to`, two RFC 3339 times of a job (UTC, as sphd writes them).
pub fn seconds_between(from: &str, to: &str) -> anyhow::Result<f64> {
    Ok(unix_seconds(to)? - unix_seconds(from)?)
}

/// `YYYY-MM-DDTHH:MM:SS[.fraction]Z` as seconds since 1970.
pub fn unix_seconds(time: &str) -> anyhow::Result<f64> {
    let bad = || anyhow::anyhow!("{time:?} is not an RFC 3339 UTC time");
    let rest = time.strip_suffix('Z').ok_or_else(bad)?;
    let (date, clock) = rest.split_once('T').ok_or_else(bad)?;
    let date: Vec<i64> = date.split('-').map(str::parse).collect::<Result<_, _>>()?;
    let clock: Vec<f64> = clock.split(':').map(str::parse).collect::<Result<_, _>>()?;
    let (&[y, m, d], &[h, min, s]) = (date.as_slice(), clock.as_slice()) else {
        return Err(bad());
    };
    // Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (Hinnant's algorithm).
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * ((m + 9) % 12) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Ok(days as f64 * 86_400.0 + h * 3600.0 + min * 60.0 + s)
}
