//! PLACEHOLDER API, being implemented: the MCAP recorder of a job (DESIGN.md §2).

use std::path::{Path, PathBuf};

use sph_engine::Frame;
use sph_proto::{DiagnosticsRecord, StatusRecord};

/// Why recording failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Mcap(String),
}

/// Writes one job's MCAP file.
#[derive(Debug)]
pub struct Recorder {
    _path: PathBuf,
}

impl Recorder {
    /// Starts `{path}.partial` with the case stored in it.
    pub fn create(path: &Path, _case_json: &str) -> Result<Self, RecordError> {
        Ok(Recorder {
            _path: path.to_path_buf(),
        })
    }
    pub fn diagnostics(&mut self, _d: &DiagnosticsRecord) -> Result<(), RecordError> {
        Ok(())
    }
    pub fn particles(&mut self, _f: &Frame) -> Result<(), RecordError> {
        Ok(())
    }
    pub fn status(&mut self, _s: &StatusRecord) -> Result<(), RecordError> {
        Ok(())
    }
    /// Closes the file and renames `.partial` to its final name.
    pub fn finish(self) -> Result<PathBuf, RecordError> {
        Ok(self._path)
    }
}
