//! Where a recording is written (`.partial`) and where it ends (the final name), and making a
//! rename durable.

use std::ffi::OsString;
use std::fs::File;
use std::path::{Path, PathBuf};

/// `{path}.partial`, where a recording is written until it is finished.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut s: OsString = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// The final name of a `….partial` file, `None` when the name does not end in `.partial`.
pub fn final_path(partial: &Path) -> Option<PathBuf> {
    let s = partial.to_str()?;
    let stem = s.strip_suffix(".partial")?;
    (!stem.is_empty()).then(|| PathBuf::from(stem))
}

/// Makes a rename durable (best effort: not every platform can open a directory).
pub(crate) fn sync_dir(path: &Path) {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_names() {
        let p = Path::new("/data/jobs/7/run.mcap");
        assert_eq!(
            partial_path(p),
            PathBuf::from("/data/jobs/7/run.mcap.partial")
        );
        assert_eq!(final_path(&partial_path(p)).as_deref(), Some(p));
        assert_eq!(final_path(Path::new("run.mcap")), None);
        assert_eq!(final_path(Path::new(".partial")), None);
    }
}
