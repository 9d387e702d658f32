//! Jobs on disk: `DATA/jobs/{id}/case.json` (the case as submitted), `status.json` (the
//! `JobInfo`, replaced atomically on every status change) and `recording.mcap` (written as
//! `recording.mcap.partial` until the job ends).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use sph_proto::{JobInfo, JobStatus, StatusRecord};

use super::job::apply_status;

use crate::ids;

const CASE: &str = "case.json";
const STATUS: &str = "status.json";
const RECORDING: &str = "recording.mcap";
const PARTIAL: &str = "recording.mcap.partial";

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

    /// Creates the job's directory with its case and status.
    pub fn create(&self, info: &JobInfo, case_json: &str) -> anyhow::Result<()> {
        let dir = self.dir(&info.id);
        fs::create_dir(&dir).with_context(|| format!("creating {}", dir.display()))?;
        write_atomically(&dir.join(CASE), case_json.as_bytes())?;
        self.write_status(info)
    }

    /// Replaces `status.json`: written to a temporary file, synced, then renamed over it.
    pub fn write_status(&self, info: &JobInfo) -> anyhow::Result<()> {
        let json = serde_json::to_vec_pretty(info).context("serializing the job status")?;
        write_atomically(&self.dir(&info.id).join(STATUS), &json)
    }

    /// Removes a job and all its files.
    pub fn remove(&self, id: &str) -> anyhow::Result<()> {
        let dir = self.dir(id);
        fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))
    }

    /// Every job on disk. A partial recording is recovered by `recover`, which gets the partial
    /// file and the reason "interrupted" and returns the recovered file's final status. A job
    /// that was queued or running when the server stopped takes that status, or else is failed
    /// with error "interrupted". Directories without a readable status are skipped (logged).
    pub fn load_all(
        &self,
        recover: impl Fn(&Path, &str) -> anyhow::Result<StatusRecord>,
    ) -> anyhow::Result<Vec<JobInfo>> {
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
            match self.load(id, &recover) {
                Ok(info) => jobs.push(info),
                Err(e) => tracing::warn!(job = id, error = format!("{e:#}"), "job skipped"),
            }
        }
        jobs.sort_by(|a, b| a.id.cmp(&b.id));
        Ok(jobs)
    }

    fn load(
        &self,
        id: &str,
        recover: &impl Fn(&Path, &str) -> anyhow::Result<StatusRecord>,
    ) -> anyhow::Result<JobInfo> {
        let path = self.dir(id).join(STATUS);
        let text = fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        let mut info: JobInfo =
            serde_json::from_slice(&text).with_context(|| format!("parsing {}", path.display()))?;
        anyhow::ensure!(info.id == id, "{} names job {}", path.display(), info.id);
        let partial = self.partial(id);
        let mut recorded_end = None;
        if partial.exists() && !self.recording(id).exists() {
            match recover(&partial, INTERRUPTED) {
                Ok(end) => recorded_end = Some(end).filter(|s| s.status.is_terminal()),
                Err(e) => tracing::warn!(
                    job = id,
                    error = format!("{e:#}"),
                    "partial recording not recovered"
                ),
            }
        }
        if !info.status.is_terminal() {
            // The recovered recording ends with "interrupted" at its last step, or with the
            // terminal status of a run that finished but crashed while closing its file: the
            // job takes the recording's word, so that the two agree.
            let end = recorded_end.unwrap_or_else(|| StatusRecord {
                status: JobStatus::Failed,
                step: info.step,
                t: info.t,
                error: Some(INTERRUPTED.into()),
            });
            tracing::warn!(
                job = id,
                was = info.status.as_str(),
                now = end.status.as_str(),
                "job interrupted"
            );
            apply_status(&mut info, &end);
            self.write_status(&info)?;
        }
        Ok(info)
    }
}

/// Writes `bytes` to `path` so that readers see the old file or the new one, never a part.
fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("json.tmp");
    let result = (|| {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.with_context(|| format!("writing {}", path.display()))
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
            .load_all(|p, reason| {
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
            .load_all(|_, _| anyhow::bail!("no partial here"))
            .unwrap();
        assert_eq!(again[1].error.as_deref(), Some(INTERRUPTED));
        store.remove(&a).unwrap();
        assert_eq!(
            store
                .load_all(|_, _| anyhow::bail!("no partial here"))
                .unwrap()
                .len(),
            1
        );
    }
}
