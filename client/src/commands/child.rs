//! Runs a case in a child `sph --json run` process and reads its summary: `sph study` and
//! `sph bench` measure each run this way, so its peak RSS (VmHWM) is that run's alone.

use std::path::{Path, PathBuf};

use serde_json::Value;

/// Runs `sph --json run FILE --threads N [--steps S]`; the error is the child's last error
/// line, or why it could not start or be read.
pub fn run_json(file: &Path, threads: usize, steps: Option<u64>) -> Result<Value, String> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("sph"));
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["--json", "run"])
        .arg(file)
        .args(["--threads", &threads.to_string()]);
    if let Some(s) = steps {
        cmd.args(["--steps", &s.to_string()]);
    }
    let out = cmd.output().map_err(|e| format!("cannot start sph: {e}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let line = err
            .lines()
            .rfind(|l| l.starts_with("error"))
            .unwrap_or("failed")
            .trim_start_matches("error: ");
        return Err(line.to_string());
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("unreadable summary: {e}"))
}
