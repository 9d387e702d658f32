//! `sph`: run, submit, watch, replay and plot SPH cases.
//!
//! Exit codes: 0 success; 1 a job failed or the server refused an operation; 2 a usage error or
//! an invalid case.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use sph_client::api::Api;
use sph_client::commands;

#[derive(Debug, Parser)]
#[command(
    name = "sph",
    version,
    about = "Run, submit, watch, replay and plot SPH simulation cases"
)]
struct Cli {
    /// The sphd server.
    #[arg(
        long,
        global = true,
        env = "SPH_SERVER",
        default_value = "http://127.0.0.1:8080"
    )]
    server: String,
    /// Bearer token for a server started with --token.
    #[arg(long, global = true, env = "SPH_TOKEN", hide_env_values = true)]
    token: Option<String>,
    /// File holding the bearer token (keeps it out of `ps` and the environment).
    #[arg(long, global = true, env = "SPH_TOKEN_FILE", conflicts_with = "token")]
    token_file: Option<PathBuf>,
    /// Machine output: one JSON object per line.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a case locally (no server) and print a summary with the errors against the exact
    /// solution when the case declares one.
    Run {
        case: PathBuf,
        /// Write the MCAP recording (`.mcap`) or the final particle state (`.csv`).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Rayon threads (default: all cores).
        #[arg(long, env = "SPH_THREADS")]
        threads: Option<usize>,
        /// Stop after this many steps, before the end time if need be.
        #[arg(long)]
        steps: Option<u64>,
    },
    /// Check a case file and report every problem with its JSON pointer.
    Validate { case: PathBuf },
    /// Print the JSON Schema of the case format.
    Schema,
    /// Submit a case to the server.
    Submit {
        case: PathBuf,
        /// Follow the job's live stream until it ends.
        #[arg(long)]
        follow: bool,
    },
    /// Follow a job's stream (from step 0, then live).
    Watch {
        id: String,
        /// Only every N-th step.
        #[arg(long)]
        every: Option<u64>,
    },
    /// List jobs, newest first.
    List {
        #[arg(long, default_value_t = 20)]
        limit: usize,
    },
    /// Show one job.
    Status { id: String },
    /// Cancel a queued or running job.
    Cancel { id: String },
    /// Delete a finished job and its data.
    Delete { id: String },
    /// Download a job's MCAP recording.
    Download {
        id: String,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Replay a recording (a local .mcap file, or a job on the server) as a diagnostics timeline.
    Replay {
        source: String,
        /// Playback speed in simulation seconds per wall second; 0 means as fast as possible.
        #[arg(long, default_value_t = 0.0)]
        speed: f64,
    },
    /// Measure whole-case throughput: particle-steps/s (fluid, and fluid + boundary), pair
    /// interactions/s, ns per pair, the time split by phase and bytes per particle (peak RSS),
    /// each size in its own child process. Without a case, runs the default suite.
    Bench {
        /// A preset (sod_1d, sod_3d, dam_break_2d, dam_break_3d) or a case file; default: the
        /// suite (sod_1d 1e3–1e5, sod_3d 1e5–1e6, dam_break_2d 4e3–1e6, dam_break_3d 1e5–1e6).
        case: Option<String>,
        /// Target particle counts, fluid + boundary (the spacing is refined to reach them);
        /// default: the suite's sizes, or the case's own resolution.
        #[arg(long, value_delimiter = ',')]
        particles: Vec<f64>,
        /// Steps per run; default: to the end time for a case at its own resolution, else
        /// about 2e7 particle-steps.
        #[arg(long)]
        steps: Option<u64>,
        /// Thread counts to compare.
        #[arg(long, value_delimiter = ',', default_value = "1,2")]
        threads: Vec<usize>,
        /// Smaller suite sizes (seconds, not minutes).
        #[arg(long)]
        quick: bool,
        /// Runs per size and thread count; the median by rate is reported.
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Where the scaled case files go.
        #[arg(long, default_value = "bench")]
        dir: PathBuf,
    },
    /// Run the cartesian product of variants of a case and measure the speed/accuracy trade:
    /// errors against the reference, wall time, steps, particles, peak memory, drifts.
    Study {
        case: PathBuf,
        /// `KEY=v1,v2,…` with KEY a JSON pointer (`/sph/kernel`) or `resolution` (refines every
        /// spacing by the factor); repeat for a product.
        #[arg(long, required = true)]
        vary: Vec<String>,
        /// Output directory for study.json, study.csv, study.md and the charts.
        #[arg(short, long, default_value = "study")]
        output: PathBuf,
        /// Run the variants as jobs on the server instead of locally.
        #[arg(long)]
        remote: bool,
        /// Local variants run at once (default: one per core, each on one thread).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Draw energies and momentum against time and, when the case declares a reference, the
    /// run against it (shock-tube profiles, hydrostatic pressure, channel-flow profiles,
    /// dam-break front, Taylor–Green decay, cavity centre line).
    Plot {
        /// An MCAP recording, or a case (.json) to run first (in memory, not recorded).
        recording: PathBuf,
        /// Output file, .svg or .png.
        #[arg(short, long, default_value = "plot.svg")]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let json = cli.json;
    let api = || {
        let token = match &cli.token_file {
            Some(path) => Some(sph_client::api::read_token_file(path)?),
            None => cli.token.clone(),
        };
        Api::new(&cli.server, token)
    };
    let result = match cli.command {
        Command::Run {
            case,
            output,
            threads,
            steps,
        } => commands::run(&case, output.as_deref(), threads, steps, json),
        Command::Validate { case } => commands::validate(&case, json),
        Command::Schema => {
            println!("{}", sph_proto::case_schema_text());
            Ok(())
        }
        Command::Submit { case, follow } => api()
            .map_err(Into::into)
            .and_then(|a| commands::submit(&a, &case, follow, json)),
        Command::Watch { id, every } => api()
            .map_err(Into::into)
            .and_then(|a| commands::watch(&a, &id, every, json)),
        Command::List { limit } => api()
            .map_err(Into::into)
            .and_then(|a| commands::list(&a, limit, json)),
        Command::Status { id } => api()
            .map_err(Into::into)
            .and_then(|a| commands::status(&a, &id, json)),
        Command::Cancel { id } => api()
            .map_err(Into::into)
            .and_then(|a| commands::cancel(&a, &id, json)),
        Command::Delete { id } => api()
            .map_err(Into::into)
            .and_then(|a| commands::delete(&a, &id, json)),
        Command::Download { id, output } => {
            let out = output.unwrap_or_else(|| PathBuf::from(format!("{id}.mcap")));
            api()
                .map_err(Into::into)
                .and_then(|a| commands::download(&a, &id, &out, json))
        }
        Command::Replay { source, speed } => {
            if !(speed >= 0.0 && speed.is_finite()) {
                Err(commands::Failure::usage(format!(
                    "--speed must be ≥ 0 and finite, got {speed}"
                )))
            } else if Path::new(&source).exists() || source.ends_with(".mcap") {
                commands::replay_file(Path::new(&source), speed, json)
            } else {
                api()
                    .map_err(Into::into)
                    .and_then(|a| commands::replay_job(&a, &source, speed, json))
            }
        }
        Command::Plot { recording, output } => commands::plot(&recording, &output),
        Command::Bench {
            case,
            particles,
            steps,
            threads,
            quick,
            repeat,
            dir,
        } => commands::bench(
            &commands::BenchOptions {
                case,
                particles,
                steps,
                threads,
                quick,
                repeat,
                dir,
            },
            json,
        ),
        Command::Study {
            case,
            vary,
            output,
            remote,
            jobs,
        } => {
            let place = if remote {
                api().map(commands::Where::Server).map_err(Into::into)
            } else {
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                let jobs = jobs.unwrap_or(cores).max(1);
                Ok(commands::Where::Local {
                    jobs,
                    threads: (cores / jobs).max(1),
                })
            };
            place.and_then(|p| commands::study(&case, &vary, p, &output, json))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
