//! Errors of parsing and validating a case, each located by an RFC 6901 JSON pointer.

use std::fmt;

/// One problem in a case: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// RFC 6901 JSON pointer from the document root, e.g. `/particles/1/spacing`; empty for
    /// the document itself.
    pub pointer: String,
    /// What is wrong, naming the offending value.
    pub detail: String,
}

impl FieldError {
    /// A problem at `pointer`.
    pub fn new(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        FieldError {
            pointer: pointer.into(),
            detail: detail.into(),
        }
    }
}

impl fmt::Display for FieldError {
    /// `pointer: detail`, or the detail alone for the document root (no dangling `: `).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.pointer.is_empty() {
            write!(f, "{}", self.detail)
        } else {
            write!(f, "{}: {}", self.pointer, self.detail)
        }
    }
}

/// Every problem found while validating a case (never empty when returned as an error).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ValidationErrors(pub Vec<FieldError>);

impl ValidationErrors {
    /// The problems, in document order.
    pub fn errors(&self) -> &[FieldError] {
        &self.0
    }
}

impl fmt::Display for ValidationErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ValidationErrors {}

/// Why a case was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CaseError {
    /// The text is not JSON, or does not have the case's shape: a syntax error, a value of the
    /// wrong type, a missing required key or an unknown key (a server answers 400).
    #[error("malformed case JSON{}: {detail}", at(pointer))]
    Json {
        /// Where serde stopped, as an RFC 6901 pointer.
        pointer: String,
        /// serde's message.
        detail: String,
    },
    /// The case is well-formed but its values are not acceptable (a server answers 422).
    #[error("invalid case:\n{0}")]
    Invalid(ValidationErrors),
}

impl CaseError {
    /// Every problem as `{pointer, detail}`, for problem+json `errors`.
    pub fn errors(&self) -> Vec<FieldError> {
        match self {
            CaseError::Json { pointer, detail } => vec![FieldError::new(pointer, detail)],
            CaseError::Invalid(errors) => errors.0.clone(),
        }
    }
}

impl From<ValidationErrors> for CaseError {
    fn from(errors: ValidationErrors) -> Self {
        CaseError::Invalid(errors)
    }
}

/// ` at /pointer`, or nothing for the document root.
fn at(pointer: &str) -> String {
    if pointer.is_empty() {
        String::new()
    } else {
        format!(" at {pointer}")
    }
}

/// Turns a serde_path_to_error path into an RFC 6901 pointer (`~` → `~0`, `/` → `~1`). serde
/// reports a missing key at the object that lacks it, so the key named in serde's message
/// ``missing field `end` `` (`detail`) is appended: the pointer names the field itself.
pub(crate) fn pointer_of(path: &serde_path_to_error::Path, detail: &str) -> String {
    let mut pointer = parent_pointer(path);
    if let Some(field) = missing_field(detail) {
        pointer.push('/');
        pointer.push_str(&escape_token(field));
    }
    pointer
}

/// The key of serde's ``missing field `key` `` message, if that is what `detail` says.
fn missing_field(detail: &str) -> Option<&str> {
    let rest = detail.strip_prefix("missing field `")?;
    rest.split_once('`').map(|(field, _)| field)
}

fn parent_pointer(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut pointer = String::new();
    for segment in path.iter() {
        let token = match segment {
            Segment::Seq { index } => index.to_string(),
            Segment::Map { key } => key.clone(),
            Segment::Enum { variant } => variant.clone(),
            Segment::Unknown => continue,
        };
        pointer.push('/');
        pointer.push_str(&escape_token(&token));
    }
    pointer
}

/// Escapes one RFC 6901 reference token.
pub(crate) fn escape_token(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}
