//! Jobs on disk: `DATA/jobs/{id}/case.json` (the case as submitted), `status.json` (the
//! `JobInfo`, replaced atomically on every status change), `recording.mcap` (written as
//! `recording.mcap.partial` until the job ends) and `checkpoints/` (runner/src/checkpoint/).
//! At start-up a job that was running resumes from its newest checkpoint that reads back whole
//! and that its recording reaches; without one it is failed "interrupted".
//!
//! A full disk must not lose jobs: a failed write removes its temporary file, a failed create
//! removes the job's directory, a status that cannot be replaced atomically is overwritten in
//! place, and every job directory is listed at start-up, whatever state its files are in.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use sph_proto::{JobInfo, JobStatus, StatusRecord};
use sph_runner::checkpoint::{Checkpoint, CheckpointDir};
use sph_runner::recorder::{is_storage_full, resume_source_path};

use super::job::apply_status;

use crate::ids;

const CASE: &str = "case.json";
const STATUS: &str = "status.json";
const RECORDING: &str = "recording.mcap";
const PARTIAL: &str = "recording.mcap.partial";
const CHECKPOINTS: &str = "checkpoints";

/// A job found on disk at start-up.
#[derive(Debug)]
pub struct Loaded {
    pub info: JobInfo,
    /// The checkpoint a job that was running resumes from.
    pub resume: Option<Checkpoint>,
}

/// Why a job was failed at start-up.
pub const INTERRUPTED: &str = "interrupted";

/// The `DATA/jobs` directory.
#[derive(Debug, Clone)]
pub struct Store {
    root: PathBuf,
}

impl Store {
    /// Opens (creating if needed) `data/jobs`.
    pub fn open(data: &Path) -> anyhow::Result<Store> {
        let root = data.join("jobs");
        fs::create_dir_all(&root).with_context(|| format!("creating {}", root.display()))?;
        Ok(Store { root })
    }

    pub fn dir(&self, id: &str) -> PathBuf {
        self.root.join(id)
    }

    pub fn recording(&self, id: &str) -> PathBuf {
        self.dir(id).join(RECORDING)
    }

    pub fn partial(&self, id: &str) -> PathBuf {
        self.dir(id).join(PARTIAL)
    }

    /// Replaces the job's case (a job continued to a later end), atomically.
    pub fn write_case(&self, id: &str, case_json: &str) -> anyhow::Result<()> {
        write_atomically(&self.case(id), case_json.as_bytes())
    }

    /// The job's checkpoints, of which `keep` rolling ones are kept.
    pub fn checkpoints(&self, id: &str, keep: usize) -> CheckpointDir {
        CheckpointDir::new(self.dir(id).join(CHECKPOINTS), keep)
    }

    pub fn case(&self, id: &str) -> PathBuf {
        self.dir(id).join(CASE)
    }

    /// Bytes available to the server on the data directory's file system.
    pub fn free_bytes(&self) -> std::io::Result<u64> {
        let stat = rustix::fs::statvfs(&self.root)?;
        Ok(stat.f_bavail.saturating_mul(stat.f_frsize))
    }

    /// Creates the job's directory with its case and status; on failure nothing is left.
    pub fn create(&self, info: &JobInfo, case_json: &str) -> anyhow::Result<()> {
        let dir = self.dir(&info.id);
        fs::create_dir(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let written = write_atomically(&dir.join(CASE), case_json.as_bytes())
            .and_then(|()| write_atomically(&dir.join(STATUS), &status_json(info)?));
        if written.is_err() {
            let _ = fs::remove_dir_all(&dir);
        }
        written
    }

    /// Replaces `status.json`: written to a temporary file, synced, then renamed over it. On a
    /// full disk (no room for the temporary file) the file is overwritten in place instead:
    /// truncating frees its blocks, which the new status, about as long, then reuses.
    pub fn write_status(&self, info: &JobInfo) -> anyhow::Result<()> {
        let json = status_json(info)?;
        let path = self.dir(&info.id).join(STATUS);
        match write_atomically(&path, &json) {
            Err(e) if is_storage_full(e.as_ref()) && path.exists() => {
                overwrite(&path, &json).with_context(|| format!("overwriting {}", path.display()))
            }
            other => other,
        }
    }

    /// Removes a job and all its files; a directory already gone is not an error.
    pub fn remove(&self, id: &str) -> anyhow::Result<()> {
        let dir = self.dir(id);
        match fs::remove_dir_all(&dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            other => other.with_context(|| format!("removing {}", dir.display())),
        }
    }

    /// Every job on disk, by id (creation order). A partial recording is recovered by
    /// `recover`, which gets the partial file and the reason "interrupted" and returns the
    /// recovered file's final status. A job that was running when the server stopped takes
    /// that status, or else is failed with error "interrupted"; a queued job stays queued (the
    /// caller queues it again). A job directory whose status cannot be read is listed as
    /// failed, naming why, so that it can still be seen and deleted.
    pub fn load_all(
        &self,
        recover: impl Fn(&Path, &str) -> anyhow::Result<StatusRecord>,
    ) -> anyhow::Result<Vec<Loaded>> {
        let mut jobs = Vec::new();
        let entries =
            fs::read_dir(&self.root).with_context(|| format!("reading {}", self.root.display()))?;
        for entry in entries {
            let entry = entry.context("listing jobs")?;
            let name = entry.file_name();
            let Some(id) = name.to_str().filter(|id| ids::is_valid(id)) else {
                tracing::warn!(path = %entry.path().display(), "not a job directory, skipped");
                continue;
            };
            let loaded = match self.read_status(id) {
                Ok(info) => self.settle(info, &recover),
                Err(e) => {
                    tracing::warn!(job = id, error = format!("{e:#}"), "job status unreadable");
                    Loaded {
                        info: self.unreadable(id, &format!("{e:#}")),
                        resume: None,
                    }
                }
            };
            jobs.push(loaded);
        }
        jobs.sort_by(|a, b| a.info.id.cmp(&b.info.id));
        Ok(jobs)
    }

    /// [`Store::load_all`]'s infos alone.
    #[cfg(test)]
    fn load_all_infos(
        &self,
        recover: impl Fn(&Path, &str) -> anyhow::Result<StatusRecord>,
    ) -> anyhow::Result<Vec<JobInfo>> {
        Ok(self
            .load_all(recover)?
            .into_iter()
            .map(|l| l.info)
            .collect())
    }

    fn read_status(&self, id: &str) -> anyhow::Result<JobInfo> {
        let path = self.dir(id).join(STATUS);
        let text = fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        let info: JobInfo =
            serde_json::from_slice(&text).with_context(|| format!("parsing {}", path.display()))?;
        anyhow::ensure!(info.id == id, "{} names job {}", path.display(), info.id);
        Ok(info)
    }

    /// The job as it stands after a stop: its partial recording recovered, an interrupted run
    /// failed (and written down, when the disk allows).
    fn settle(
        &self,
        mut info: JobInfo,
        recover: &impl Fn(&Path, &str) -> anyhow::Result<StatusRecord>,
    ) -> Loaded {
        let id = info.id.clone();
        let mut reason = INTERRUPTED.to_string();
        if info.status == JobStatus::Running {
            match self.resume_point(&id) {
                Ok(Some(checkpoint)) => {
                    return Loaded {
                        info,
                        resume: Some(checkpoint),
                    }
                }
                Ok(None) => {}
                Err(why) => reason = format!("{INTERRUPTED}: {why}"),
            }
        }
        let partial = self.partial(&id);
        let source = resume_source_path(&self.recording(&id));
        if source.exists() && !partial.exists() {
            // A resume that was cut short: the earlier recording is the one to keep.
            let _ = fs::rename(&source, &partial);
        }
        let mut recorded_end = None;
        if partial.exists() && !self.recording(&id).exists() {
            match recover(&partial, &reason) {
                Ok(end) => recorded_end = Some(end).filter(|s| s.status.is_terminal()),
                Err(e) => tracing::warn!(
                    job = id,
                    error = format!("{e:#}"),
                    "partial recording not recovered"
                ),
            }
        }
        if info.status == JobStatus::Running {
            // The recovered recording ends with "interrupted" at its last step, or with the
            // terminal status of a run that finished but crashed while closing its file: the
            // job takes the recording's word, so that the two agree.
            let end = recorded_end.unwrap_or_else(|| StatusRecord {
                status: JobStatus::Failed,
                step: info.step,
                t: info.t,
                error: Some(reason.clone()),
            });
            tracing::warn!(
                job = id,
                was = info.status.as_str(),
                now = end.status.as_str(),
                "job interrupted"
            );
            apply_status(&mut info, &end);
            if let Err(e) = self.write_status(&info) {
                tracing::warn!(job = id, error = format!("{e:#}"), "status not written");
            }
        }
        Loaded { info, resume: None }
    }

    /// The checkpoint a job that was running resumes from: the newest that reads back whole at
    /// a step its recording reaches (the recording is continued from it). `None` without
    /// checkpoints, or when the recording already ends the run; an error naming why when
    /// there are checkpoints but none will do.
    fn resume_point(&self, id: &str) -> Result<Option<Checkpoint>, String> {
        let dir = self.checkpoints(id, 1);
        if dir.list().is_empty() {
            return Ok(None);
        }
        let recording = self.recording(id);
        let source = [resume_source_path(&recording), self.partial(id)]
            .into_iter()
            .find(|p| p.exists())
            .ok_or("its recording is missing")?;
        let mut last_step = None;
        let mut ended = false;
        let _ = sph_runner::recording::for_each_message_lenient(&source, |_, m| {
            match m {
                sph_runner::recording::Message::Diagnostics(d) => last_step = Some(d.step),
                sph_runner::recording::Message::Status(s) => ended |= s.status.is_terminal(),
                _ => {}
            }
            std::ops::ControlFlow::Continue(())
        });
        if ended {
            return Ok(None);
        }
        let last_step = last_step.ok_or("its recording holds no step")?;
        let (checkpoint, skipped) = dir.newest_valid(Some(last_step));
        for e in &skipped {
            tracing::warn!(job = id, error = %e, "checkpoint passed over");
        }
        match checkpoint {
            Some(c) => Ok(Some(c)),
            None => Err(format!(
                "no checkpoint to resume from at or before step {last_step}, the last recorded{}",
                skipped.iter().map(|e| format!("; {e}")).collect::<String>()
            )),
        }
    }

    /// A failed job standing for a directory without a readable status: named after its case
    /// when that is readable, created when its id says.
    fn unreadable(&self, id: &str, why: &str) -> JobInfo {
        let case = fs::read_to_string(self.case(id))
            .ok()
            .and_then(|text| sph_proto::parse_case_spec(&text).ok());
        let mut info = JobInfo {
            id: id.to_string(),
            name: case.as_ref().map(|c| c.name.clone()).unwrap_or_default(),
            status: JobStatus::Failed,
            step: 0,
            t: 0.0,
            t_end: case.as_ref().map_or(0.0, |c| c.time.end),
            particles: 0,
            created: created_at(id),
            started: None,
            finished: None,
            error: None,
            resumed: Vec::new(),
            checkpoint: None,
        };
        apply_status(
            &mut info,
            &StatusRecord {
                status: JobStatus::Failed,
                step: 0,
                t: 0.0,
                error: Some(format!("the job's status could not be read: {why}")),
            },
        );
        info
    }
}

/// The creation time an id holds (ULIDs start with it), as RFC 3339.
fn created_at(id: &str) -> String {
    ulid::Ulid::from_string(id)
        .ok()
        .and_then(|u| {
            time::OffsetDateTime::from(u.datetime())
                .format(&time::format_description::well_known::Rfc3339)
                .ok()
        })
        .unwrap_or_else(ids::now_rfc3339)
}

fn status_json(info: &JobInfo) -> anyhow::Result<Vec<u8>> {
    serde_json::to_vec_pretty(info).context("serializing the job status")
}

/// Writes `bytes` to `path` so that readers see the old file or the new one, never a part.
/// A failed write leaves no temporary file behind.
fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("json.tmp");
    let result = (|| {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.with_context(|| format!("writing {}", path.display()))
}

/// Replaces the content of `path` in place (not atomic: the last resort of a full disk).
fn overwrite(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = fs::OpenOptions::new()
        .write(true)
        .truncate(true)
        .open(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::ids::now_rfc3339;

    fn info(id: &str, status: JobStatus) -> JobInfo {
        JobInfo {
            id: id.into(),
            name: "n".into(),
            status,
            step: 3,
            t: 0.5,
            t_end: 1.0,
            particles: 10,
            created: now_rfc3339(),
            started: None,
            finished: None,
            error: None,
            resumed: Vec::new(),
            checkpoint: None,
        }
    }

    #[test]
    fn jobs_round_trip_and_unfinished_ones_are_interrupted() {
        let tmp = tempfile::tempdir().unwrap();
        let store = Store::open(tmp.path()).unwrap();
        let (a, b) = (ids::new_id(), ids::new_id());
        store.create(&info(&a, JobStatus::Succeeded), "{}").unwrap();
        store.create(&info(&b, JobStatus::Running), "{}").unwrap();
        fs::write(store.partial(&b), b"partial").unwrap();
        fs::create_dir(tmp.path().join("jobs/junk")).unwrap();
        let recovered = std::cell::RefCell::new(Vec::new());
        let jobs = store
            .load_all_infos(|p, reason| {
                recovered
                    .borrow_mut()
                    .push((p.to_path_buf(), reason.to_string()));
                Ok(StatusRecord {
                    status: JobStatus::Failed,
                    step: 7,
                    t: 0.7,
                    error: Some(reason.into()),
                })
            })
            .unwrap();
        assert_eq!(jobs.len(), 2);
        assert_eq!(jobs[0].status, JobStatus::Succeeded);
        assert_eq!(jobs[1].status, JobStatus::Failed);
        assert_eq!(jobs[1].error.as_deref(), Some(INTERRUPTED));
        assert_eq!(jobs[1].step, 7, "the step of the recovered recording");
        assert_eq!(
            recovered.into_inner(),
            [(store.partial(&b), INTERRUPTED.to_string())]
        );
        // The interruption is persisted.
        let again = store
            .load_all_infos(|_, _| anyhow::bail!("no partial here"))
            .unwrap();
        assert_eq!(again[1].error.as_deref(), Some(INTERRUPTED));
        store.remove(&a).unwrap();
        assert_eq!(
            store
                .load_all_infos(|_, _| anyhow::bail!("no partial here"))
                .unwrap()
                .len(),
            1
        );
    }

    #[test]
    fn queued_jobs_stay_queued_and_broken_ones_are_listed_failed() {
        let tmp = tempfile::tempdir().unwrap();
        let store = Store::open(tmp.path()).unwrap();
        let (queued, corrupt, missing) = (ids::new_id(), ids::new_id(), ids::new_id());
        let case = r#"{"name":"q","dimension":1,
            "domain":{"min":[0.0],"max":[1.0],"boundaries":["periodic"]},
            "particles":[{"box":{"min":[0.0],"max":[1.0]},"spacing":0.1,"density":1.0,
                          "pressure":1.0}],
            "time":{"end":2.5}}"#;
        store
            .create(&info(&queued, JobStatus::Queued), "{}")
            .unwrap();
        store
            .create(&info(&corrupt, JobStatus::Succeeded), case)
            .unwrap();
        fs::write(store.dir(&corrupt).join(STATUS), b"{ torn").unwrap();
        fs::create_dir(store.dir(&missing)).unwrap();
        let jobs = store
            .load_all_infos(|_, _| anyhow::bail!("no partial here"))
            .unwrap();
        let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
        assert_eq!(ids, [&queued, &corrupt, &missing]);
        assert_eq!(jobs[0].status, JobStatus::Queued);
        for broken in &jobs[1..] {
            assert_eq!(broken.status, JobStatus::Failed);
            let why = broken.error.as_deref().unwrap();
            assert!(
                why.starts_with("the job's status could not be read"),
                "{why}"
            );
            assert!(broken.finished.is_some());
            assert!(broken.created.starts_with("20"), "{}", broken.created);
        }
        assert!(jobs[1].error.as_deref().unwrap().contains("parsing"));
        assert!(jobs[2].error.as_deref().unwrap().contains("reading"));
        // The name and end time come from the case when the status cannot give them.
        assert_eq!((jobs[1].name.as_str(), jobs[1].t_end), ("q", 2.5));
        assert_eq!(jobs[2].name, "");
        for id in [&corrupt, &missing] {
            store.remove(id).unwrap();
            assert!(!store.dir(id).exists());
        }
        store.remove(&missing).unwrap(); // already gone: not an error
    }

    #[test]
    fn a_failed_write_leaves_no_temporary_file() {
        let tmp = tempfile::tempdir().unwrap();
        let store = Store::open(tmp.path()).unwrap();
        let id = ids::new_id();
        store.create(&info(&id, JobStatus::Running), "{}").unwrap();
        // A directory where status.json goes: the rename fails.
        let status = store.dir(&id).join(STATUS);
        fs::remove_file(&status).unwrap();
        fs::create_dir_all(status.join("in-the-way")).unwrap();
        assert!(store.write_status(&info(&id, JobStatus::Failed)).is_err());
        let names: Vec<String> = fs::read_dir(store.dir(&id))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(!names.iter().any(|n| n.ends_with(".tmp")), "{names:?}");
    }
}
