//! `sphd`'s configuration: command-line flags, each also read from an `SPHD_*` variable.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::Parser;
use sph_proto::Limits;

/// The SPH simulation server: REST jobs, live WebSocket diagnostics, MCAP recordings.
#[derive(Debug, Clone, Parser)]
#[command(name = "sphd", version, about)]
pub struct Config {
    /// Address to listen on.
    #[arg(long, env = "SPHD_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,

    /// Data directory: jobs live in DATA/jobs/{id}/.
    #[arg(long, env = "SPHD_DATA", default_value = "sphd-data")]
    pub data: PathBuf,

    /// Jobs running at once; more wait in the FIFO queue.
    #[arg(long, env = "SPHD_MAX_JOBS", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub max_jobs: u32,

    /// Threads of the rayon pool that all jobs share (0: one per core).
    #[arg(long, env = "SPHD_THREADS", default_value_t = 0)]
    pub threads: usize,

    /// Jobs allowed to wait in the queue; beyond that a submission gets 503.
    #[arg(long, env = "SPHD_QUEUE", default_value_t = 64)]
    pub queue: usize,

    /// Largest request body in bytes (413 beyond).
    #[arg(long, env = "SPHD_MAX_BODY", default_value_t = 1 << 20)]
    pub max_body: usize,

    /// Largest geometry file a case may carry, in bytes, and the most all of them may total
    /// (422 at the file's pointer beyond). `POST /v1/jobs` accepts a body of `--max-body` plus
    /// room for this much geometry (base64 or multipart).
    #[arg(long, env = "SPHD_MAX_GEOMETRY_BYTES", default_value_t = 16 << 20)]
    pub max_geometry_bytes: u64,

    /// Largest number of particles a case may ask for (422 beyond).
    #[arg(long, env = "SPHD_MAX_PARTICLES", default_value_t = 2_000_000)]
    pub max_particles: usize,

    /// Largest `time.max_steps` a case may ask for (422 beyond).
    #[arg(long, env = "SPHD_MAX_STEPS", default_value_t = 10_000_000)]
    pub max_steps: u64,

    /// Largest number of output frames a case may ask for, ⌈time.end / frame_interval⌉ + 1
    /// (422 at /output/frame_interval beyond).
    #[arg(long, env = "SPHD_MAX_FRAMES", default_value_t = 100_000)]
    pub max_frames: u64,

    /// Largest recording in bytes: a job whose MCAP file grows past it fails.
    #[arg(long, env = "SPHD_MAX_RECORDING_BYTES", default_value_t = 8 << 30)]
    pub max_recording_bytes: u64,

    /// Bearer token required by every endpoint but /v1/health (reads too, unless
    /// --public-read); none if unset. Letters, digits and `-._~+` only.
    #[arg(
        long,
        env = "SPHD_TOKEN",
        hide_env_values = true,
        conflicts_with = "token_file"
    )]
    pub token: Option<String>,

    /// Recordings read at once by `/diagnostics`, `/replay` and the catch-up of a stream (each
    /// holds about one chunk in memory); beyond, 503 with `Retry-After`.
    #[arg(long, env = "SPHD_MAX_HEAVY_READS", default_value_t = 8,
          value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub max_heavy_reads: u64,
    /// File holding the bearer token (surrounding whitespace ignored), so that it stays out
    /// of `ps` and the environment.
    #[arg(long, env = "SPHD_TOKEN_FILE")]
    pub token_file: Option<PathBuf>,

    /// A second token that allows reads only (GET: jobs, cases, recordings, streams).
    #[arg(
        long,
        env = "SPHD_READ_TOKEN",
        hide_env_values = true,
        conflicts_with = "read_token_file"
    )]
    pub read_token: Option<String>,

    /// File holding the read-only token.
    #[arg(long, env = "SPHD_READ_TOKEN_FILE")]
    pub read_token_file: Option<PathBuf>,

    /// With a token, leave every read (GET) open to anyone; only changes need the token.
    #[arg(long, env = "SPHD_PUBLIC_READ")]
    pub public_read: bool,

    /// Submissions are refused (507) while the data directory has less free space than this.
    #[arg(long, env = "SPHD_MIN_FREE_BYTES", default_value_t = 64 << 20)]
    pub min_free_bytes: u64,

    /// On SIGTERM or SIGINT: seconds the running jobs and open requests get to finish
    /// (running jobs stop at their next step, their recordings are closed) before sphd exits.
    #[arg(long, env = "SPHD_SHUTDOWN_GRACE_SECONDS", default_value_t = 10)]
    pub shutdown_grace_seconds: u64,

    /// Seconds a client has to send a request's headers; the connection is closed after.
    #[arg(long, env = "SPHD_HEADER_TIMEOUT_SECONDS", default_value_t = 10,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub header_timeout_seconds: u64,

    /// Seconds a client has to send a request's body (408 after).
    #[arg(long, env = "SPHD_BODY_TIMEOUT_SECONDS", default_value_t = 10,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub body_timeout_seconds: u64,

    /// Connections served at once (WebSockets included); more are answered 503 and closed.
    #[arg(long, env = "SPHD_MAX_CONNECTIONS", default_value_t = 256,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub max_connections: u32,

    /// Live messages buffered per job for each watcher before it gets `lagged`.
    #[arg(long, env = "SPHD_STREAM_BUFFER", default_value_t = 4096,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub stream_buffer: u64,

    /// Latest messages a running job keeps in memory (about 500 bytes each); a watcher joining
    /// later reads the earlier steps from the recording.
    #[arg(long, env = "SPHD_STREAM_TAIL", default_value_t = 4096,
          value_parser = clap::value_parser!(u64).range(2..))]
    pub stream_tail: u64,

    /// Wall-clock seconds between a running job's checkpoints (besides its case's
    /// `output.checkpoint_interval`); a job killed with the server resumes from its newest.
    #[arg(long, env = "SPHD_CHECKPOINT_EVERY", default_value_t = 60,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub checkpoint_every: u64,

    /// Be a node of a cluster on this NATS JetStream server (`nats://HOST:PORT`, comma-separated
    /// for several), sharing jobs, records, streams and files with every other node
    /// (docs/cluster.md). Without it, sphd is standalone.
    #[arg(long, env = "SPHD_CLUSTER")]
    pub cluster: Option<String>,

    /// This node's name in the cluster (default: made up at start).
    #[arg(long, env = "SPHD_NODE_NAME", requires = "cluster")]
    pub node_name: Option<String>,

    /// A file holding the token NATS asks for.
    #[arg(
        long,
        env = "SPHD_CLUSTER_TOKEN_FILE",
        requires = "cluster",
        conflicts_with = "cluster_creds"
    )]
    pub cluster_token_file: Option<PathBuf>,

    /// A NATS credentials file (`.creds`: a JWT and its NKey seed).
    #[arg(long, env = "SPHD_CLUSTER_CREDS", requires = "cluster")]
    pub cluster_creds: Option<PathBuf>,

    /// Seconds a node holds a job without renewing its claim; past it, the job is handed to
    /// another node, which resumes it from its last checkpoint.
    #[arg(long, env = "SPHD_CLUSTER_LEASE_SECONDS", default_value_t = 15,
          value_parser = clap::value_parser!(u64).range(2..=3600))]
    pub cluster_lease_seconds: u64,

    /// Replicas of each stream, bucket and store (1 for one NATS server, 3 for a 3-node
    /// NATS cluster).
    #[arg(long, env = "SPHD_CLUSTER_REPLICAS", default_value_t = 1,
          value_parser = clap::value_parser!(u64).range(1..=5))]
    pub cluster_replicas: u64,

    /// Rolling (wall-clock) checkpoints kept per job, newest first.
    #[arg(long, env = "SPHD_CHECKPOINT_KEEP", default_value_t = 2,
          value_parser = clap::value_parser!(u64).range(1..=100))]
    pub checkpoint_keep: u64,
}

impl Config {
    /// The configuration with every default, for `data` (tests start from this).
    pub fn with_data(data: impl Into<PathBuf>) -> Self {
        let mut config = Config::parse_from(["sphd"]);
        config.data = data.into();
        config
    }

    /// The limits every submitted case is validated against.
    pub fn limits(&self) -> Limits {
        Limits {
            max_particles: self.max_particles,
            max_steps: self.max_steps,
            max_frames: self.max_frames,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_the_design() {
        let c = Config::parse_from(["sphd"]);
        assert_eq!(c.bind.to_string(), "127.0.0.1:8080");
        assert_eq!(c.max_jobs, 1);
        assert_eq!(c.queue, 64);
        assert!(c.token.is_none());
    }

    #[test]
    fn flags_override_defaults() {
        let c = Config::parse_from(["sphd", "--max-jobs", "3", "--queue", "2", "--token", "t"]);
        assert_eq!((c.max_jobs, c.queue), (3, 2));
        assert_eq!(c.token.as_deref(), Some("t"));
        assert!(Config::try_parse_from(["sphd", "--max-jobs", "0"]).is_err());
        let c = Config::parse_from(["sphd", "--max-heavy-reads", "2", "--stream-tail", "64"]);
        assert_eq!((c.max_heavy_reads, c.stream_tail), (2, 64));
        assert_eq!(Config::parse_from(["sphd"]).max_heavy_reads, 8);
        assert!(Config::try_parse_from(["sphd", "--max-heavy-reads", "0"]).is_err());
        assert!(Config::try_parse_from(["sphd", "--stream-tail", "1"]).is_err());
    }
}
