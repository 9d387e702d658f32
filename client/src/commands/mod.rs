//! The subcommands of `sph`: each file holds a subcommand's `#[derive(Args)]` struct beside the
//! code it runs, and each command returns a [`Failure`] with its exit code.

mod bench;
mod child;
mod cpu;
mod export;
mod global;
mod local;
mod nodes;
mod plot;
pub mod probes_csv;
mod remote;
mod replay;
mod study;

pub use bench::{bench, BenchArgs, BenchRow};
pub use export::{export, ExportArgs};
pub use global::GlobalArgs;
pub use local::{run, validate, RunArgs, ValidateArgs};
pub use nodes::nodes;
pub use plot::{plot, PlotArgs};
pub use probes_csv::{probes, ProbesArgs};
pub use remote::{
    cancel, continue_job, delete, download, list, status, submit, watch, ContinueArgs,
    DownloadArgs, JobArgs, ListArgs, SubmitArgs, WatchArgs,
};
pub use replay::{replay, ReplayArgs};
pub use study::{study, StudyArgs, Where};

use crate::api::ApiError;

/// A command's failure: exit code 1 (a job failed, the server refused) or 2 (usage, invalid
/// input), and one readable line.
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    pub fn usage(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
    pub fn failed(message: impl Into<String>) -> Self {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

impl From<ApiError> for Failure {
    fn from(e: ApiError) -> Self {
        // A server that says the request is malformed or invalid (400/413/422) means usage.
        let code = match &e {
            ApiError::Problem(line)
                if ["400 ", "413 ", "422 "].iter().any(|p| line.starts_with(p)) =>
            {
                2
            }
            _ => 1,
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

impl From<crate::LoadError> for Failure {
    fn from(e: crate::LoadError) -> Self {
        Failure::usage(e.to_string())
    }
}
