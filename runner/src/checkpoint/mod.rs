//! Checkpoints: the complete state a run's next step depends on, in a file of its own
//! (docs/checkpoints.md). `image.rs` the state as named values and the engine's visitors that
//! fill it and restore from it; `format.rs` the bytes (magic, version, JSON header, payload,
//! CRC-32); `store.rs` a job's folder of them (atomic writes, the newest K kept, the newest valid
//! one found); `schedule.rs` when the next is due. The run loop (`run.rs`) adds its own state —
//! the frame schedule, the reference's history, the first diagnostics — under `run.` names.

mod format;
mod image;
mod schedule;
mod store;

use std::path::{Path, PathBuf};

use sph_engine::AnySimulation;

pub use format::{decode_header, FormatError, Header, VERSION};
pub use image::{Capture, Restore, StateImage, Value};
pub use schedule::{CheckpointSchedule, Due};
pub use store::{CheckpointDir, Kind, Written};

/// One checkpoint in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// The case as submitted.
    pub case_json: String,
    pub dimension: usize,
    pub image: StateImage,
}

/// Why a checkpoint could not be written or read, naming its file.
#[derive(Debug, thiserror::Error)]
#[error("checkpoint {}: {reason}", path.display())]
pub struct CheckpointError {
    pub path: PathBuf,
    pub reason: String,
    /// The file system's error, when that was the cause (a full disk is told apart by it).
    #[source]
    pub io: Option<std::io::Error>,
}

impl CheckpointError {
    pub fn io(path: &Path, e: std::io::Error) -> Self {
        CheckpointError {
            path: path.to_path_buf(),
            reason: e.to_string(),
            io: Some(e),
        }
    }

    pub fn format(path: &Path, reason: impl std::fmt::Display) -> Self {
        CheckpointError {
            path: path.to_path_buf(),
            reason: reason.to_string(),
            io: None,
        }
    }
}

impl Checkpoint {
    /// The state of `sim` (its ghosts are dropped: the next step rebuilds them) and of the run
    /// (`run`, under `run.` names) for the case `case_json`.
    pub fn capture(
        sim: &mut AnySimulation,
        run: StateImage,
        case_json: &str,
    ) -> Result<Self, sph_engine::EngineError> {
        let mut capture = Capture::default();
        sim.visit_state(&mut capture)?;
        let mut image = capture.image;
        image.values.extend(run.values);
        Ok(Checkpoint {
            case_json: case_json.to_string(),
            dimension: sim.dimension(),
            image,
        })
    }

    /// Restores `sim` (built from this checkpoint's case, or a branch's) from it: `exact` for a
    /// restart, which must find every value it needs; a branch keeps what the checkpoint lacks.
    pub fn restore_into(
        &self,
        sim: &mut AnySimulation,
        exact: bool,
    ) -> Result<(), sph_engine::EngineError> {
        if sim.dimension() != self.dimension {
            return Err(sph_engine::EngineError::InvalidScene(format!(
                "checkpoint: a {}D state, the case is {}D",
                self.dimension,
                sim.dimension()
            )));
        }
        sim.visit_state(&mut Restore::new(&self.image, exact))
    }

    pub fn step(&self) -> u64 {
        self.image.count("step").unwrap_or(0)
    }

    pub fn time(&self) -> f64 {
        self.image.real("t").unwrap_or(0.0)
    }

    /// Writes the checkpoint's bytes to `w` as it goes; returns how many.
    pub fn write_to(&self, w: &mut impl std::io::Write) -> std::io::Result<u64> {
        format::write(
            w,
            &self.case_json,
            self.dimension,
            self.step(),
            self.time(),
            &self.image,
        )
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        format::encode(
            &self.case_json,
            self.dimension,
            self.step(),
            self.time(),
            &self.image,
        )
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Self, FormatError> {
        let (header, image) = format::decode(bytes)?;
        if image.count("step").ok() != Some(header.step) {
            return Err(FormatError::Header(
                "the header's step is not the state's".into(),
            ));
        }
        Ok(Checkpoint {
            case_json: header.case,
            dimension: header.dimension,
            image,
        })
    }

    /// The header of the checkpoint file at `path` alone (its step and time, for choosing one),
    /// reading no more of the file than the header.
    pub fn read_header(path: &Path) -> Result<Header, CheckpointError> {
        use std::io::Read;
        let io = |e: std::io::Error| CheckpointError::io(path, e);
        let mut f = std::fs::File::open(path).map_err(io)?;
        let mut head = vec![0u8; 16];
        f.read_exact(&mut head).map_err(io)?;
        let len = u32::from_le_bytes(head[12..16].try_into().expect("4 bytes")) as usize;
        // `decode_header` refuses a wrong magic, version or an oversized length first.
        if let Err(e) = decode_header(&head) {
            if !matches!(e, FormatError::Truncated { .. }) {
                return Err(CheckpointError::format(path, e));
            }
        }
        let mut rest = Vec::new();
        f.take(len as u64).read_to_end(&mut rest).map_err(io)?;
        head.extend_from_slice(&rest);
        decode_header(&head)
            .map(|(h, _)| h)
            .map_err(|e| CheckpointError::format(path, e))
    }

    /// Reads and checks the checkpoint file at `path`.
    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|e| CheckpointError::io(path, e))?;
        Self::from_bytes(&bytes).map_err(|e| CheckpointError::format(path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_alone_is_read_and_checked() {
        let mut image = StateImage::default();
        image.push("step", Value::Count(12));
        image.push("t", Value::Real(0.25));
        image.push(
            "x",
            Value::Reals {
                width: 1,
                data: vec![1.0; 1000],
            },
        );
        let c = Checkpoint {
            case_json: "{}".into(),
            dimension: 1,
            image,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.sphc");
        std::fs::write(&path, c.to_bytes()).unwrap();
        let header = Checkpoint::read_header(&path).unwrap();
        assert_eq!((header.step, header.t, header.entries.len()), (12, 0.25, 3));
        std::fs::write(&path, b"PK\x03\x04 and more than sixteen bytes").unwrap();
        let e = Checkpoint::read_header(&path).unwrap_err();
        assert!(e.reason.contains("not a checkpoint"), "{e}");
        std::fs::write(&path, &c.to_bytes()[..20]).unwrap();
        assert!(Checkpoint::read_header(&path)
            .unwrap_err()
            .reason
            .contains("truncated"));
    }
}
