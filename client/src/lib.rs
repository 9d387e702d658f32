//! `sph-client`: the `sph` command line.

pub mod api;
pub mod commands;
pub mod follow;
pub mod output;
pub mod plot;
pub mod study;

/// Reads and validates a case file.
pub fn load_case(path: &std::path::Path) -> Result<sph_proto::Case, LoadError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| LoadError::Io(format!("{}: {e}", path.display())))?;
    sph_proto::parse_case(&text, &sph_proto::Limits::default()).map_err(|e| {
        let lines: Vec<String> = e.errors().iter().map(|f| f.to_string()).collect();
        LoadError::Invalid(format!("{}: {}", path.display(), lines.join("; ")))
    })
}

/// Why a case could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{0}")]
    Io(String),
    #[error("{0}")]
    Invalid(String),
}
