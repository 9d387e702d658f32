//! `sph`: run, submit, watch, replay, plot and export SPH cases.
//!
//! Each subcommand's arguments are a `#[derive(Args)]` struct beside its code in `commands/`;
//! this file only names the subcommands and hands each its arguments.
//!
//! Exit codes: 0 success; 1 a job failed or the server refused an operation; 2 a usage error or
//! an invalid case; 141 the output was closed before it ended (`closed_output.rs`).

mod closed_output;

use std::panic::{self, AssertUnwindSafe};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use sph_client::commands::{self, Failure, GlobalArgs};

#[derive(Debug, Parser)]
#[command(
    name = "sph",
    version,
    about = "Run, submit, watch, replay and plot SPH simulation cases"
)]
struct Cli {
    #[command(flatten)]
    global: GlobalArgs,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a case locally (no server) and print a summary with the errors against the exact
    /// solution when the case declares one.
    Run(commands::RunArgs),
    /// Check a case file and report every problem with its JSON pointer.
    Validate(commands::ValidateArgs),
    /// Print the JSON Schema of the case format.
    Schema,
    /// Submit a case to the server.
    Submit(commands::SubmitArgs),
    /// Follow a job's stream (from step 0, then live).
    Watch(commands::WatchArgs),
    /// List jobs, newest first.
    List(commands::ListArgs),
    /// Show one job.
    Status(commands::JobArgs),
    /// Cancel a queued or running job (it keeps a final checkpoint: `sph continue` runs it on).
    Cancel(commands::JobArgs),
    /// Run a succeeded, cancelled or paused job on from its checkpoint, as the same job.
    Continue(commands::ContinueArgs),
    /// Delete a finished job and its data.
    Delete(commands::JobArgs),
    /// Download a job's MCAP recording.
    Download(commands::DownloadArgs),
    /// List the server's nodes: a cluster's live ones (their address, run slots, running jobs
    /// and the age of their latest heartbeat), or a standalone server itself.
    Nodes,
    /// Replay a recording (a local .mcap file, or a job on the server) as a diagnostics timeline.
    Replay(commands::ReplayArgs),
    /// Measure whole-case throughput: particle-steps/s (fluid, and fluid + boundary), pair
    /// interactions/s, ns per pair, the time split by phase and bytes per particle (peak RSS),
    /// each size in its own child process. Without a case, runs the default suite.
    Bench(commands::BenchArgs),
    /// Run the cartesian product of variants of a case and measure the speed/accuracy trade:
    /// errors against the reference, wall time, steps, particles, peak memory, drifts.
    Study(commands::StudyArgs),
    /// Draw energies and momentum against time and, when the case declares a reference, the
    /// run against it (shock-tube profiles, hydrostatic pressure, channel-flow profiles,
    /// dam-break front, Taylor–Green decay, cavity centre line).
    Plot(commands::PlotArgs),
    /// Write a recording as ParaView files: one VTK XML file per frame (.vtp or .vtu, fluid
    /// and wall particles with every recorded field) and a .pvd collection with the times.
    Export(commands::ExportArgs),
    /// Write a recording's probe samples (points, lines, wave gauges, forces) as CSV: one row
    /// per value, `t,step,probe,kind,point,quantity,value`.
    Probes(commands::ProbesArgs),
}

/// Runs `command`; only the subcommands that talk to the server build its client.
fn dispatch(command: Command, global: &GlobalArgs) -> Result<(), Failure> {
    let json = global.json;
    match command {
        Command::Run(a) => commands::run(&a, json),
        Command::Validate(a) => commands::validate(&a.case, json),
        Command::Schema => {
            println!("{}", sph_proto::case_schema_text());
            Ok(())
        }
        Command::Submit(a) => commands::submit(&global.api()?, &a, json),
        Command::Continue(a) => commands::continue_job(&global.api()?, &a, json),
        Command::Watch(a) => commands::watch(&global.api()?, &a.id, a.every, json),
        Command::List(a) => commands::list(&global.api()?, a.limit, json),
        Command::Status(a) => commands::status(&global.api()?, &a.id, json),
        Command::Cancel(a) => commands::cancel(&global.api()?, &a.id, json),
        Command::Delete(a) => commands::delete(&global.api()?, &a.id, json),
        Command::Download(a) => commands::download(&global.api()?, &a.id, &a.output_path(), json),
        Command::Nodes => commands::nodes(&global.api()?, json),
        Command::Replay(a) => commands::replay(&a, global),
        Command::Bench(a) => commands::bench(&a, json),
        Command::Study(a) => commands::study(
            &a.case,
            &a.vary,
            a.place(global)?,
            a.from.as_deref(),
            &a.output,
            json,
        ),
        Command::Plot(a) => commands::plot(&a.recording, &a.output),
        Command::Export(a) => commands::export(&a, json),
        Command::Probes(a) => commands::probes(&a),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    closed_output::install();
    match panic::catch_unwind(AssertUnwindSafe(|| dispatch(cli.command, &cli.global))) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(f)) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
        Err(payload) if closed_output::is_closed_output(payload.as_ref()) => {
            ExitCode::from(closed_output::STATUS)
        }
        Err(payload) => panic::resume_unwind(payload),
    }
}
