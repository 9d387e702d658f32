//! `sph`: run, validate and inspect SPH cases.
//!
//! Exit codes: 0 success; 1 a run failed; 2 a usage error or an invalid case.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use sph_proto::DiagnosticsRecord;
use sph_runner::ObserverError;
use sph_runner::{self as runner, Observer, RunSummary};

#[derive(Debug, Parser)]
#[command(name = "sph", version, about = "Run and inspect SPH simulation cases")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a case locally and print a summary (errors against the exact solution when the case
    /// declares one).
    Run {
        /// The case JSON file.
        case: PathBuf,
        /// Write the final particle state to this CSV file.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Rayon threads (default: all cores).
        #[arg(long, env = "SPH_THREADS")]
        threads: Option<usize>,
        /// Print the summary as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Check a case file and report every problem with its JSON pointer.
    Validate {
        case: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Print the JSON Schema of the case format.
    Schema,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            case,
            output,
            threads,
            json,
        } => run(case, output, threads, json),
        Command::Validate { case, json } => match sph_client::load_case(&case) {
            Ok(c) => {
                if json {
                    println!(
                        "{}",
                        serde_json::json!({"valid": true, "name": c.name, "particles": c.particle_count()})
                    );
                } else {
                    println!(
                        "{}: valid, {} particles in {}D",
                        case.display(),
                        c.particle_count(),
                        c.dimension
                    );
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Command::Schema => {
            println!("{}", sph_proto::case_schema_text());
            ExitCode::SUCCESS
        }
    }
}

/// Shows a progress bar over simulation time.
struct Progress {
    bar: ProgressBar,
    end: f64,
}

impl Observer for Progress {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        if d.step.is_multiple_of(16) || d.t >= self.end {
            self.bar.set_position((d.t / self.end * 1000.0) as u64);
            self.bar
                .set_message(format!("step {} t {:.4}/{}", d.step, d.t, self.end));
        }
        Ok(())
    }
}

fn run(path: PathBuf, output: Option<PathBuf>, threads: Option<usize>, json: bool) -> ExitCode {
    let case = match sph_client::load_case(&path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        pool = pool.num_threads(n);
    }
    let pool = match pool.build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start {threads:?} threads: {e}");
            return ExitCode::from(2);
        }
    };
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% ETA {eta} {msg}",
        )
        .expect("valid template"),
    );
    let mut progress = Progress {
        bar: bar.clone(),
        end: case.time.end,
    };
    let result = pool.install(|| runner::run(&case, &mut progress));
    bar.finish_and_clear();
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {}: run failed: {e}", case.name);
            return ExitCode::from(1);
        }
    };
    if let Some(out) = &output {
        if let Err(e) = sph_client::output::write_csv(out, &summary.final_frame) {
            eprintln!("error: {}: {e}", out.display());
            return ExitCode::from(1);
        }
    }
    if json {
        println!(
            "{}",
            summary_json(&case.name, &summary, pool.current_num_threads())
        );
    } else {
        print_summary(&case.name, &summary, pool.current_num_threads());
    }
    ExitCode::SUCCESS
}

fn summary_json(name: &str, s: &RunSummary, threads: usize) -> serde_json::Value {
    let mut v = serde_json::json!({
        "name": name,
        "particles": s.particles,
        "steps": s.steps,
        "t": s.last.t,
        "threads": threads,
        "wall_seconds": s.wall.as_secs_f64(),
        "particle_steps_per_second": s.particle_steps_per_second(),
        "energy_drift": s.energy_drift(),
        "momentum_change": s.momentum_change(),
        "mean_neighbours": s.last.mean_neighbours,
    });
    if let Some(e) = &s.shock_tube {
        v["shock_tube"] = serde_json::json!({
            "l1_density": e.l1_density, "l1_velocity": e.l1_velocity,
            "l1_pressure": e.l1_pressure, "l1_internal_energy": e.l1_internal_energy,
            "linf_density": e.linf_density, "particles": e.particles,
            "shock_position": e.shock_position, "exact_shock_position": e.exact_shock_position,
        });
    }
    v
}

fn print_summary(name: &str, s: &RunSummary, threads: usize) {
    println!(
        "{name}: {} particles, {} steps to t = {}",
        s.particles, s.steps, s.last.t
    );
    println!(
        "  wall time      {:.3} s on {threads} threads ({:.3e} particle-steps/s)",
        s.wall.as_secs_f64(),
        s.particle_steps_per_second()
    );
    println!("  energy drift   {:+.3e} (relative)", s.energy_drift());
    println!(
        "  momentum Δ     {:.3e} (walls exchange momentum; 0 when periodic)",
        s.momentum_change()
    );
    println!(
        "  neighbours     {:.1} mean, {} max",
        s.last.mean_neighbours, s.last.max_neighbours
    );
    if let Some(e) = &s.shock_tube {
        println!(
            "  L1 vs exact    (particle mean over the reference region, {} particles)",
            e.particles
        );
        println!("    density          {:.5}", e.l1_density);
        println!("    velocity         {:.5}", e.l1_velocity);
        println!("    pressure         {:.5}", e.l1_pressure);
        println!("    internal energy  {:.5}", e.l1_internal_energy);
        if let (Some(x), Some(xe)) = (e.shock_position, e.exact_shock_position) {
            println!(
                "  shock at       x = {x:.4} (exact {xe:.4}, off by {:+.4})",
                x - xe
            );
        }
    }
}
