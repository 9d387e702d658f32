//! The options every subcommand accepts (clap's `global`): the server, its token, and machine
//! output.

use std::path::PathBuf;

use clap::Args;

use super::Failure;
use crate::api::{read_token_file, Api};

#[derive(Debug, Args)]
pub struct GlobalArgs {
    /// The sphd server.
    #[arg(
        long,
        global = true,
        env = "SPH_SERVER",
        default_value = "http://127.0.0.1:8080"
    )]
    pub server: String,
    /// Bearer token for a server started with --token.
    #[arg(long, global = true, env = "SPH_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// File holding the bearer token (keeps it out of `ps` and the environment).
    #[arg(long, global = true, env = "SPH_TOKEN_FILE", conflicts_with = "token")]
    pub token_file: Option<PathBuf>,
    /// Machine output: one JSON object per line.
    #[arg(long, global = true)]
    pub json: bool,
}

impl GlobalArgs {
    /// The REST client of `--server`, with the token of `--token-file` or `--token`. Built only
    /// by the subcommands that talk to the server, so a bad token file fails only those.
    pub fn api(&self) -> Result<Api, Failure> {
        let token = match &self.token_file {
            Some(path) => Some(read_token_file(path)?),
            None => self.token.clone(),
        };
        Ok(Api::new(&self.server, token)?)
    }
}
