//! A full disk, for real: the data directory on a 4 MiB tmpfs. A job that fills it fails with
//! a plain reason, leaves no temporary files and a terminal status, its partial recording is
//! served; later submissions get 507 and leave nothing; after a restart on the full disk the
//! job is listed and DELETE frees its space.
//!
//! Mounting needs root: without it the test prints why and passes without checking anything
//! (CI runs as root).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{config, refined_case, Server, SMALL_CASE};
use reqwest::StatusCode;
use serde_json::Value;
use sph_proto::{JobInfo, JobStatus};

/// A tmpfs mounted on a temporary directory, unmounted when dropped (even after a panic).
struct Tmpfs {
    dir: tempfile::TempDir,
}

impl Tmpfs {
    fn mount(size: &str) -> Result<Tmpfs, String> {
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .output()
            .map_err(|e| format!("cannot run mount: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "mount failed: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        Ok(Tmpfs { dir })
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let unmounted = Command::new("umount").arg(self.dir.path()).status();
        if !unmounted.is_ok_and(|s| s.success()) {
            // Still busy (a panic left the server running): detach it anyway.
            let _ = Command::new("umount")
                .arg("-l")
                .arg(self.dir.path())
                .status();
        }
    }
}

/// Every file under `dir`.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(files(&path));
        } else {
            out.push(path);
        }
    }
    out
}

fn temporary_files(dir: &Path) -> Vec<PathBuf> {
    files(dir)
        .into_iter()
        .filter(|p| {
            let name = p.to_string_lossy();
            name.ends_with(".tmp") || name.ends_with(".recovering")
        })
        .collect()
}

/// Fills what is left of the file system with one file.
fn fill(path: &Path) {
    use std::io::Write;
    let mut file = std::fs::File::create(path).unwrap();
    let block = vec![0u8; 4096];
    while file.write_all(&block).is_ok() {}
    let _ = file.write_all(&[0]);
}

fn job_dirs(data: &Path) -> usize {
    std::fs::read_dir(data.join("jobs")).unwrap().count()
}

async fn post(server: &Server, case: &str) -> reqwest::Response {
    server
        .http
        .post(server.url("/v1/jobs"))
        .body(case.to_string())
        .send()
        .await
        .unwrap()
}

#[tokio::test]
async fn a_full_disk_fails_the_job_plainly_and_loses_nothing() {
    let mount = match Tmpfs::mount("4m") {
        Ok(m) => m,
        // CI runs as root and sets SPH_REQUIRE_TMPFS: there a missing mount is a failure.
        Err(why) if std::env::var_os("SPH_REQUIRE_TMPFS").is_some() => {
            panic!("SPH_REQUIRE_TMPFS is set but a tmpfs cannot be mounted: {why}")
        }
        Err(why) => {
            println!("SKIPPED: needs a tmpfs mount (root): {why}");
            return;
        }
    };
    let data = mount.path();
    let mut cfg = config(data);
    cfg.min_free_bytes = 1 << 20;
    // The case asks for 500,001 frames (it fills the disk long before its end).
    cfg.max_frames = 1_000_000;
    let server = Server::start(cfg.clone()).await;

    // 4000 particles, a frame every few steps: megabytes within a second.
    let big =
        refined_case(10, 1000.0).replace(r#""frame_interval": 0.05"#, r#""frame_interval": 0.002"#);
    let job = server.submit(&big).await;
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Failed);
    assert_eq!(
        done.error.as_deref(),
        Some("no space left on device while writing the recording")
    );
    assert_eq!(temporary_files(data), Vec::<PathBuf>::new());
    let dir = data.join("jobs").join(&job.id);
    let stored: JobInfo =
        serde_json::from_slice(&std::fs::read(dir.join("status.json")).unwrap()).unwrap();
    assert_eq!(
        (stored.status, stored.error),
        (done.status, done.error.clone())
    );
    // The recording could not be finished (no room to copy it): what was written is served.
    let r = server.get(&format!("/v1/jobs/{}/recording", job.id)).await;
    assert_eq!(r.status(), StatusCode::OK);
    let bytes = r.bytes().await.unwrap();
    assert!(bytes.len() > 1 << 20 && bytes.starts_with(b"\x89MCAP0\r\n"));

    // Below the margin: 507, and nothing is stored.
    let r = post(&server, SMALL_CASE).await;
    assert_eq!(r.status(), StatusCode::INSUFFICIENT_STORAGE);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    assert_eq!(job_dirs(data), 1);
    server.stop().await;

    // Without a margin the disk itself refuses: 507 again, no orphan directory.
    let filler = data.join("filler");
    fill(&filler);
    let mut no_margin = cfg.clone();
    no_margin.min_free_bytes = 0;
    let server = Server::start(no_margin).await;
    let r = post(&server, SMALL_CASE).await;
    assert_eq!(r.status(), StatusCode::INSUFFICIENT_STORAGE);
    let problem: Value = r.json().await.unwrap();
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("no space left"),
        "{problem}"
    );
    assert_eq!(job_dirs(data), 1);
    assert_eq!(temporary_files(data), Vec::<PathBuf>::new());

    // After the restart on the full disk the job is listed, and DELETE frees its space.
    let list = server.list().await;
    assert_eq!(list.jobs.len(), 1);
    assert_eq!(list.jobs[0].status, JobStatus::Failed);
    let r = server
        .http
        .delete(server.url(&format!("/v1/jobs/{}", job.id)))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    assert!(!dir.exists());
    server.stop().await;

    std::fs::remove_file(&filler).unwrap();
    let server = Server::start(cfg).await;
    let small = server.submit(SMALL_CASE).await;
    assert_eq!(
        server.wait_finished(&small.id).await.status,
        JobStatus::Succeeded
    );
    assert_eq!(temporary_files(data), Vec::<PathBuf>::new());
    server.stop().await;
    drop(mount);
}
