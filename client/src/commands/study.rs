//! `sph study CASE --vary KEY=v1,v2 …`: runs every variant (locally as child `sph run`
//! processes, in parallel, or as jobs on a server) and writes the study reports.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::Value;

use super::{Failure, GlobalArgs};
use crate::api::Api;
use crate::study::{self, StudyRow, Variant};

/// `sph study`'s arguments.
#[derive(Debug, Args)]
pub struct StudyArgs {
    pub case: PathBuf,
    /// `KEY=v1,v2,…` with KEY a JSON pointer (`/sph/kernel`) or `resolution` (refines every
    /// spacing by the factor); repeat for a product.
    #[arg(long, required = true)]
    pub vary: Vec<String>,
    /// Output directory for study.json, study.csv, study.md and the charts.
    #[arg(short, long, default_value = "study")]
    pub output: PathBuf,
    /// Run the variants as jobs on the server instead of locally.
    #[arg(long)]
    pub remote: bool,
    /// Local variants run at once (default: one per core, each on one thread).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// With `--remote`: branch every variant from one developed state, `ID@T` (an earlier
    /// job's checkpoint nearest time T); the variants may change physics and numerics, not the
    /// particles.
    #[arg(long, value_name = "ID@T")]
    pub from: Option<String>,
}

impl StudyArgs {
    /// Where the variants run: on the server with `--remote`, else `--jobs` child processes
    /// sharing the cores.
    pub fn place(&self, global: &GlobalArgs) -> Result<Where, Failure> {
        if self.remote {
            global.api().map(Where::Server)
        } else {
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            let jobs = self.jobs.unwrap_or(cores).max(1);
            Ok(Where::Local {
                jobs,
                threads: (cores / jobs).max(1),
            })
        }
    }
}

/// How a study runs its variants.
#[derive(Debug, Clone)]
pub enum Where {
    /// Child processes, `jobs` at a time, each with `threads` rayon threads.
    Local {
        jobs: usize,
        threads: usize,
    },
    Server(Api),
}

pub fn study(
    case_path: &Path,
    vary: &[String],
    place: Where,
    from: Option<&str>,
    out: &Path,
    json: bool,
) -> Result<(), Failure> {
    let (_, mut text) = crate::read_case(case_path)?;
    if let Some(from) = from {
        if !matches!(place, Where::Server(_)) {
            return Err(Failure::usage(
                "--from branches from a job of the server: give --remote too",
            ));
        }
        text = super::remote::with_initial_state(&text, from)?;
    }
    let base: Value = serde_json::from_str(&text)
        .map_err(|e| Failure::usage(format!("{}: {e}", case_path.display())))?;
    let varies = vary
        .iter()
        .map(|v| study::parse_vary(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::usage)?;
    if varies.is_empty() {
        return Err(Failure::usage("give at least one --vary KEY=v1,v2,…"));
    }
    let variants = study::expand(&base, &varies).map_err(Failure::usage)?;
    // Every variant must be a valid case before anything runs.
    for v in &variants {
        sph_proto::parse_case(&v.case.to_string(), &Default::default()).map_err(|e| {
            let lines: Vec<String> = e.errors().iter().map(|f| f.to_string()).collect();
            Failure::usage(format!(
                "variant {} ({}): {}",
                v.index,
                describe(v),
                lines.join("; ")
            ))
        })?;
    }
    let dir = out.join("variants");
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure::failed(format!("{}: {e}", dir.display())))?;
    let bar = ProgressBar::new(variants.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} variants {msg}",
        )
        .expect("template"),
    );
    let rows = Arc::new(Mutex::new(Vec::new()));
    let queue = Arc::new(Mutex::new(variants.clone()));
    let workers = match &place {
        Where::Local { jobs, .. } => (*jobs).max(1),
        Where::Server(_) => variants.len().clamp(1, 8),
    };
    std::thread::scope(|s| {
        for _ in 0..workers {
            let (queue, rows, bar, place, dir) =
                (queue.clone(), rows.clone(), bar.clone(), &place, &dir);
            s.spawn(move || loop {
                let Some(v) = queue.lock().expect("queue").pop() else {
                    break;
                };
                let row = match place {
                    Where::Local { threads, .. } => run_local(&v, dir, *threads),
                    Where::Server(api) => run_remote(&v, dir, api),
                };
                bar.set_message(format!("last: v{:03} {}", v.index, row.status));
                bar.inc(1);
                rows.lock().expect("rows").push(row);
            });
        }
    });
    bar.finish_and_clear();
    let mut rows = std::mem::take(&mut *rows.lock().expect("rows"));
    rows.sort_by_key(|r| r.index);
    study::pareto_front(&mut rows);
    let name = base["name"].as_str().unwrap_or("case");
    let written =
        study::write_reports(out, name, &rows).map_err(|e| Failure::failed(format!("{e:#}")))?;
    if json {
        for r in &rows {
            println!("{}", serde_json::to_string(r).unwrap_or_default());
        }
    } else {
        print!(
            "{}",
            std::fs::read_to_string(out.join("study.md")).unwrap_or_default()
        );
        for w in written {
            println!("wrote {}", w.display());
        }
    }
    let failed = rows.iter().filter(|r| r.status != "succeeded").count();
    if failed > 0 {
        return Err(Failure::failed(format!(
            "{failed} of {} variants did not succeed",
            rows.len()
        )));
    }
    Ok(())
}

fn describe(v: &Variant) -> String {
    v.params
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn empty_row(v: &Variant, status: String) -> StudyRow {
    StudyRow {
        index: v.index,
        params: v.params.clone(),
        status,
        particles: None,
        steps: None,
        wall_seconds: None,
        peak_rss_bytes: None,
        energy_drift: None,
        momentum_change: None,
        errors: BTreeMap::new(),
        primary_error: None,
        pareto: false,
    }
}

/// Runs one variant as `sph run FILE --json` and reads its summary.
fn run_local(v: &Variant, dir: &Path, threads: usize) -> StudyRow {
    let file = dir.join(format!("v{:03}.json", v.index));
    if let Err(e) = std::fs::write(
        &file,
        serde_json::to_string_pretty(&v.case).unwrap_or_default(),
    ) {
        return empty_row(v, format!("cannot write {}: {e}", file.display()));
    }
    let s = match super::child::run_json(&file, threads, None) {
        Ok(s) => s,
        Err(e) => return empty_row(v, e),
    };
    let mut row = empty_row(v, "succeeded".into());
    row.particles = s["particles"].as_u64();
    row.steps = s["steps"].as_u64();
    row.wall_seconds = s["wall_seconds"].as_f64();
    row.peak_rss_bytes = s["peak_rss_bytes"].as_u64();
    row.energy_drift = s["energy_drift"].as_f64();
    row.momentum_change = s["momentum_change"].as_f64();
    row.primary_error = s["primary_error"].as_str().map(String::from);
    if let Some(errors) = s["errors"].as_object() {
        row.errors = errors
            .iter()
            .filter_map(|(k, v)| Some((k.clone(), v.as_f64()?)))
            .collect();
    }
    row
}

fn seconds_between(start: &str, end: &str) -> Option<f64> {
    use time::format_description::well_known::Rfc3339;
    let a = time::OffsetDateTime::parse(start, &Rfc3339).ok()?;
    let b = time::OffsetDateTime::parse(end, &Rfc3339).ok()?;
    Some((b - a).as_seconds_f64())
}

/// Runs one variant as a job on the server, then measures its recording locally.
fn run_remote(v: &Variant, dir: &Path, api: &Api) -> StudyRow {
    let job = match api.submit(&v.case.to_string()) {
        Ok(j) => j,
        Err(e) => return empty_row(v, e.to_string()),
    };
    let info = loop {
        match api.status(&job.id) {
            Ok(j) if j.status.is_terminal() => break j,
            Ok(_) => std::thread::sleep(std::time::Duration::from_millis(200)),
            Err(e) => return empty_row(v, e.to_string()),
        }
    };
    if info.status != sph_proto::JobStatus::Succeeded {
        return empty_row(
            v,
            format!(
                "{}: {}",
                info.status.as_str(),
                info.error.unwrap_or_default()
            ),
        );
    }
    let file = dir.join(format!("v{:03}.mcap", v.index));
    if let Err(e) = api.download(&job.id, &file) {
        return empty_row(v, e.to_string());
    }
    let rec = match sph_runner::recording::read(&file) {
        Ok(r) => r,
        Err(e) => return empty_row(v, format!("{}: {e}", file.display())),
    };
    let mut row = empty_row(v, "succeeded".into());
    row.particles = Some(info.particles as u64);
    // The steps this run took (a branch's start at its source's step).
    let first_step = rec.diagnostics.first().map_or(0, |d| d.step);
    row.steps = rec.diagnostics.last().map(|d| d.step - first_step);
    row.wall_seconds = info
        .started
        .as_deref()
        .zip(info.finished.as_deref())
        .and_then(|(a, b)| seconds_between(a, b));
    if let (Some(first), Some(last)) = (rec.diagnostics.first(), rec.diagnostics.last()) {
        row.energy_drift = Some(last.energy_drift_since(first));
        row.momentum_change = Some(last.momentum_change_since(first));
    }
    // The same norms `sph run` reports, from the recording's frames (the final one, and the
    // history for references judged on it).
    let case = sph_proto::parse_case(&v.case.to_string(), &Default::default()).ok();
    let report = case
        .as_ref()
        .and_then(|c| sph_runner::reference::reference_errors_over(c, &rec.frames));
    if let Some(r) = report {
        row.primary_error = Some(r.errors[0].0.to_string());
        row.errors = r.errors.iter().map(|(k, e)| (k.to_string(), *e)).collect();
    }
    row
}
