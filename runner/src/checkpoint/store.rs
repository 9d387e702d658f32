//! A job's folder of checkpoints, each written atomically (a temporary file, fsync, rename,
//! fsync of the folder): the rolling ones of the wall-clock interval, `checkpoint-<step>.sphc`,
//! of which the newest `keep` are kept, and the kept ones, `state-<step>.sphc` (at the case's
//! `output.checkpoint_interval`, before the end, at a cancel or pause), which a branch or a
//! continuation starts from.

use std::fs;
use std::path::{Path, PathBuf};

use super::{Checkpoint, CheckpointError};

const ROLLING: &str = "checkpoint-";
const KEPT: &str = "state-";
const SUFFIX: &str = ".sphc";

/// Whether a checkpoint is one of the rolling few or kept for good.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Rolling,
    Kept,
}

impl Kind {
    fn prefix(self) -> &'static str {
        match self {
            Kind::Rolling => ROLLING,
            Kind::Kept => KEPT,
        }
    }
}

/// The checkpoints of one run.
#[derive(Debug, Clone)]
pub struct CheckpointDir {
    dir: PathBuf,
    keep: usize,
}

/// A checkpoint file on disk.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub path: PathBuf,
    pub step: u64,
    pub bytes: u64,
}

impl CheckpointDir {
    /// The folder `dir` (created on the first write), keeping the newest `keep` (at least 1).
    pub fn new(dir: impl Into<PathBuf>, keep: usize) -> Self {
        CheckpointDir {
            dir: dir.into(),
            keep: keep.max(1),
        }
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The file of the checkpoint at `step`.
    pub fn file(&self, step: u64, kind: Kind) -> PathBuf {
        self.dir
            .join(format!("{}{step:012}{SUFFIX}", kind.prefix()))
    }

    /// Writes `checkpoint` atomically, then removes all but the newest `keep` rolling ones.
    pub fn save(&self, checkpoint: &Checkpoint, kind: Kind) -> Result<Written, CheckpointError> {
        let path = self.file(checkpoint.step(), kind);
        let io = |e: std::io::Error| CheckpointError::io(&path, e);
        fs::create_dir_all(&self.dir).map_err(io)?;
        let tmp = self
            .dir
            .join(format!(".{}{}.tmp", kind.prefix(), checkpoint.step()));
        let mut bytes = 0;
        let written = (|| {
            // Streamed, the checksum computed on the way: no copy of the file in memory.
            let mut f = std::io::BufWriter::with_capacity(1 << 20, fs::File::create(&tmp)?);
            bytes = checkpoint.write_to(&mut f)?;
            let f = f.into_inner().map_err(|e| e.into_error())?;
            f.sync_all()?;
            fs::rename(&tmp, &path)?;
            // The rename is durable once the folder is.
            fs::File::open(&self.dir)?.sync_all()
        })();
        if let Err(e) = written {
            let _ = fs::remove_file(&tmp);
            return Err(io(e));
        }
        let rolling = self
            .list()
            .into_iter()
            .filter(|(_, k, _)| *k == Kind::Rolling);
        for (_, _, old) in rolling.rev().skip(self.keep) {
            let _ = fs::remove_file(old);
        }
        Ok(Written {
            path,
            step: checkpoint.step(),
            bytes,
        })
    }

    /// The checkpoint files by step, oldest first (named so; not read); of a step written both
    /// ways, the kept one last.
    pub fn list(&self) -> Vec<(u64, Kind, PathBuf)> {
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut out: Vec<_> = entries
            .filter_map(|e| {
                let path = e.ok()?.path();
                let name = path.file_name()?.to_str()?;
                let (kind, rest) = match name.strip_prefix(ROLLING) {
                    Some(rest) => (Kind::Rolling, rest),
                    None => (Kind::Kept, name.strip_prefix(KEPT)?),
                };
                let step = rest.strip_suffix(SUFFIX)?.parse().ok()?;
                Some((step, kind, path))
            })
            .collect();
        out.sort_by_key(|(step, kind, _)| (*step, *kind == Kind::Kept));
        out
    }

    /// The newest checkpoint that reads back whole, at or before `max_step` if given, and why
    /// each newer one was passed over (damaged, truncated, another version).
    pub fn newest_valid(
        &self,
        max_step: Option<u64>,
    ) -> (Option<Checkpoint>, Vec<CheckpointError>) {
        let mut skipped = Vec::new();
        for (step, _, path) in self.list().into_iter().rev() {
            if max_step.is_some_and(|m| step > m) {
                continue;
            }
            match Checkpoint::read(&path) {
                Ok(c) if c.step() == step => return (Some(c), skipped),
                Ok(c) => skipped.push(CheckpointError::format(
                    &path,
                    format!("holds step {}, its name says {step}", c.step()),
                )),
                Err(e) => skipped.push(e),
            }
        }
        (None, skipped)
    }
}
