//! The recorder's errors, and telling a full disk among them.

/// Why recording (or reading a recording) failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Mcap(String),
    /// The file is an MCAP but not a recording as this crate writes it (a bad message, a
    /// frame whose arrays differ in length, a name without `.partial`…).
    #[error("{0}")]
    Format(String),
}

impl From<mcap::McapError> for RecordError {
    /// An io error stays one, so that its kind (a full disk) can still be told.
    fn from(e: mcap::McapError) -> Self {
        match e {
            mcap::McapError::Io(e) => RecordError::Io(e),
            e => RecordError::Mcap(e.to_string()),
        }
    }
}

/// The error of a job stopped by a full disk (or an exhausted quota).
pub const NO_SPACE: &str = "no space left on device while writing the recording";

/// `ENOSPC` and `EDQUOT`: Linux's numbers (std names the first `StorageFull`).
const ENOSPC: i32 = 28;
#[cfg(target_os = "linux")]
const EDQUOT: i32 = 122;
#[cfg(not(target_os = "linux"))]
const EDQUOT: i32 = 69;

/// Whether `e`, or any error it wraps, is a full disk or an exhausted quota. The io error may
/// sit under other errors (the recorder's, mcap's, anyhow's context) or inside another
/// `io::Error` (zstd wraps the writer's), so the whole chain is searched.
pub fn is_storage_full(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut next = Some(e);
    while let Some(e) = next {
        if let Some(io) = e.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::StorageFull
                || matches!(io.raw_os_error(), Some(ENOSPC | EDQUOT))
            {
                return true;
            }
            if io.get_ref().is_some_and(|inner| is_storage_full(inner)) {
                return true;
            }
        }
        next = e.source();
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_is_found_under_the_wrappers() {
        let full = std::io::Error::from_raw_os_error(ENOSPC);
        assert!(is_storage_full(&full));
        let quota = std::io::Error::from_raw_os_error(EDQUOT);
        assert!(is_storage_full(&quota));
        // mcap's io error, then ours (the conversion keeps it an io error).
        let ours = RecordError::from(mcap::McapError::Io(std::io::Error::from_raw_os_error(
            ENOSPC,
        )));
        assert!(is_storage_full(&ours));
        assert_ne!(
            ours.to_string(),
            "I/O error from writing, or reading a compression stream"
        );
        // An io error inside an io error (zstd's writer), boxed as an observer's error.
        let wrapped = std::io::Error::other(std::io::Error::from(std::io::ErrorKind::StorageFull));
        let boxed: crate::ObserverError = Box::new(RecordError::Io(wrapped));
        assert!(is_storage_full(&*boxed));
        let other = RecordError::Io(std::io::Error::from(std::io::ErrorKind::PermissionDenied));
        assert!(!is_storage_full(&other));
    }
}
