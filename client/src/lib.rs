//! `sph-client`: the `sph` command line.

pub mod api;
pub mod commands;
pub mod follow;
pub mod output;
pub mod plot;
pub mod study;

/// Reads and validates a case file.
pub fn load_case(path: &std::path::Path) -> Result<sph_proto::Case, LoadError> {
    read_case(path).map(|(case, _)| case)
}

/// Reads a case file once: the validated case and the text it was read from (which a
/// recording keeps as given).
pub fn read_case(path: &std::path::Path) -> Result<(sph_proto::Case, String), LoadError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| LoadError::Io(format!("{}: {e}", path.display())))?;
    let case = sph_proto::parse_case(&text, &sph_proto::Limits::default()).map_err(|e| {
        let lines: Vec<String> = e.errors().iter().map(|f| f.to_string()).collect();
        LoadError::Invalid(format!("{}: {}", path.display(), lines.join("; ")))
    })?;
    Ok((case, text))
}

/// Why a case could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{0}")]
    Io(String),
    #[error("{0}")]
    Invalid(String),
}
