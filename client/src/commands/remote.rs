//! Commands that talk to `sphd`.

use std::path::{Path, PathBuf};

use clap::Args;
use sph_proto::JobInfo;

use super::Failure;
use crate::api::Api;
use crate::follow::{follow_job, Backoff, Display};

/// `sph submit`'s arguments.
#[derive(Debug, Args)]
pub struct SubmitArgs {
    pub case: PathBuf,
    /// Follow the job's live stream until it ends.
    #[arg(long)]
    pub follow: bool,
    /// Start from an earlier job's state: `ID@T`, its checkpoint nearest simulation time T (the
    /// case's `initial_state`). The case may change physics, sph, time and output, not the
    /// particles.
    #[arg(long, value_name = "ID@T")]
    pub from: Option<String>,
}

/// `sph continue`'s arguments.
#[derive(Debug, Args)]
pub struct ContinueArgs {
    pub id: String,
    /// The later end time (a succeeded job needs one; a paused or cancelled one runs on to its
    /// own end without).
    #[arg(long)]
    pub end: Option<f64>,
    /// Follow the job's live stream until it ends.
    #[arg(long)]
    pub follow: bool,
}

/// `sph watch`'s arguments.
#[derive(Debug, Args)]
pub struct WatchArgs {
    pub id: String,
    /// Only every N-th step.
    #[arg(long)]
    pub every: Option<u64>,
}

/// `sph list`'s argument.
#[derive(Debug, Args)]
pub struct ListArgs {
    #[arg(long, default_value_t = 20)]
    pub limit: usize,
}

/// The argument of `sph status`, `sph cancel` and `sph delete`: one job.
#[derive(Debug, Args)]
pub struct JobArgs {
    pub id: String,
}

/// `sph download`'s arguments.
#[derive(Debug, Args)]
pub struct DownloadArgs {
    pub id: String,
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl DownloadArgs {
    /// `--output`, else `ID.mcap` in the current directory.
    pub fn output_path(&self) -> PathBuf {
        self.output
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.mcap", self.id)))
    }
}

fn print_job(j: &JobInfo, json: bool) {
    if json {
        println!("{}", serde_json::to_string(j).unwrap_or_default());
    } else {
        let why = j
            .error
            .as_deref()
            .map(|e| format!("  ({e})"))
            .unwrap_or_default();
        println!(
            "{}  {:<10} {:<20} step {:>8}  t {:.4}/{}{why}",
            j.id,
            j.status.as_str(),
            j.name,
            j.step,
            j.t,
            j.t_end
        );
    }
}

pub fn submit(api: &Api, args: &SubmitArgs, json: bool) -> Result<(), Failure> {
    let (path, follow) = (&args.case, args.follow);
    // Refuse locally what the server would refuse, with the same pointers; send the text as read.
    let (_, mut text) = crate::read_case(path)?;
    if let Some(from) = &args.from {
        text = with_initial_state(&text, from)?;
    }
    let job = api.submit(&text)?;
    if !follow {
        print_job(&job, json);
        return Ok(());
    }
    if !json {
        println!("submitted {} ({})", job.id, job.name);
    }
    watch_job(api, &job, None, json)
}

/// Follows the job's stream to its end, reconnecting (from the next step) when the connection
/// drops before it; exit 1 unless the job succeeded.
fn watch_job(api: &Api, job: &JobInfo, every: Option<u64>, json: bool) -> Result<(), Failure> {
    let url = api.ws_url(&format!("/v1/jobs/{}/stream", job.id), "");
    let display = std::cell::RefCell::new(Display::new(json, job.t_end));
    let followed = follow_job(
        &url,
        api.token(),
        every,
        Backoff::DEFAULT,
        |line| display.borrow().note(line),
        |m| display.borrow_mut().show(m),
    );
    let display = display.into_inner();
    if let Err(e) = followed {
        display.clear();
        return Err(Failure::failed(format!("job {}: {e}", job.id)));
    }
    if display.finish() {
        Ok(())
    } else {
        let s = display.last_status.as_ref();
        Err(Failure::failed(format!(
            "job {} {}{}",
            job.id,
            s.map_or("ended without a status", |s| s.status.as_str()),
            s.and_then(|s| s.error.as_deref())
                .map(|e| format!(": {e}"))
                .unwrap_or_default()
        )))
    }
}

pub fn watch(api: &Api, id: &str, every: Option<u64>, json: bool) -> Result<(), Failure> {
    if every == Some(0) {
        return Err(Failure::usage("--every must be ≥ 1"));
    }
    let job = api.status(id)?;
    watch_job(api, &job, every, json)
}

pub fn list(api: &Api, limit: usize, json: bool) -> Result<(), Failure> {
    let page = api.list(limit, None)?;
    for j in &page.jobs {
        print_job(j, json);
    }
    if page.jobs.is_empty() && !json {
        println!("no jobs");
    }
    Ok(())
}

pub fn status(api: &Api, id: &str, json: bool) -> Result<(), Failure> {
    print_job(&api.status(id)?, json);
    Ok(())
}

/// The case `text` with `"initial_state": {"job": ID, "time": T}` from `--from ID@T`.
pub(crate) fn with_initial_state(text: &str, from: &str) -> Result<String, Failure> {
    let (job, time) = from
        .split_once('@')
        .and_then(|(job, t)| {
            Some((
                job,
                t.parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite() && *t >= 0.0)?,
            ))
        })
        .ok_or_else(|| {
            Failure::usage(format!(
                "--from {from:?}: expected ID@T, a job id and a simulation time ≥ 0"
            ))
        })?;
    let mut case: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| Failure::usage(format!("the case is not JSON: {e}")))?;
    case["initial_state"] = serde_json::json!({"job": job, "time": time});
    Ok(case.to_string())
}

/// Runs a finished job on (`POST /v1/jobs/{id}/continue`).
pub fn continue_job(api: &Api, args: &ContinueArgs, json: bool) -> Result<(), Failure> {
    let job = api.continue_job(&args.id, args.end)?;
    if !args.follow {
        print_job(&job, json);
        return Ok(());
    }
    if !json {
        println!("continued {} to t = {}", job.id, job.t_end);
    }
    watch_job(api, &job, None, json)
}

pub fn cancel(api: &Api, id: &str, json: bool) -> Result<(), Failure> {
    api.cancel(id)?;
    if json {
        println!("{}", serde_json::json!({"id": id, "cancel": "requested"}));
    } else {
        println!("cancellation of {id} requested");
    }
    Ok(())
}

pub fn delete(api: &Api, id: &str, json: bool) -> Result<(), Failure> {
    api.delete(id)?;
    if json {
        println!("{}", serde_json::json!({"id": id, "deleted": true}));
    } else {
        println!("deleted {id}");
    }
    Ok(())
}

pub fn download(api: &Api, id: &str, out: &Path, json: bool) -> Result<(), Failure> {
    let n = api.download(id, out)?;
    if json {
        println!(
            "{}",
            serde_json::json!({"id": id, "path": out.display().to_string(), "bytes": n})
        );
    } else {
        println!("{} ({n} bytes)", out.display());
    }
    Ok(())
}
