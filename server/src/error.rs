//! `ApiError`: every error a handler returns, answered as RFC 9457 `application/problem+json`.
//! Internal failures are logged with their cause and answered with a generic detail.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use sph_proto::{CaseError, FieldError};

/// The media type of problem details (RFC 9457).
pub const PROBLEM_JSON: &str = "application/problem+json";

/// Seconds a client is told to wait when the queue is full.
pub const RETRY_AFTER_SECONDS: u32 = 5;

/// Seconds a client is told to wait when every heavy-read slot is taken.
pub const READ_RETRY_AFTER_SECONDS: u32 = 2;

/// Why a request was refused.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// A body that is not a case's JSON (400), with where parsing stopped.
    #[error("malformed case JSON")]
    MalformedCase(Vec<FieldError>),
    /// A well-formed case whose values are not acceptable (422).
    #[error("invalid case")]
    InvalidCase(Vec<FieldError>),
    /// A bad query parameter or body that is not UTF-8 (400).
    #[error("{0}")]
    BadRequest(String),
    #[error("request body larger than {limit} bytes")]
    PayloadTooLarge { limit: usize },
    #[error("missing or wrong bearer token")]
    Unauthorized,
    /// A valid token that does not allow this (403).
    #[error("{0}")]
    Forbidden(String),
    #[error("no job {0}")]
    NoSuchJob(String),
    #[error("{0}")]
    NotFound(String),
    /// The job is not in a state that allows this (409).
    #[error("{0}")]
    Conflict(String),
    #[error("the queue is full ({0} jobs waiting)")]
    QueueFull(usize),
    /// Too many recordings being read at once (503, with `Retry-After`).
    #[error("{0}")]
    Busy(String),
    /// The server is stopping (SIGTERM): it takes no new jobs (503).
    #[error("the server is shutting down: it accepts no new jobs")]
    ShuttingDown,
    /// The data directory has too little free space for another job (507).
    #[error("{0}")]
    InsufficientStorage(String),
    /// The client did not send its request (body) in time (408).
    #[error("{0}")]
    RequestTimeout(String),
    /// An answer made outside the handlers (the router's 405, a bad path's 400, a Range's
    /// 416…), turned into a problem with the same status.
    #[error("{detail}")]
    Status { status: StatusCode, detail: String },
    /// A failure of the server itself: logged, never shown.
    #[error("internal error")]
    Internal(#[from] anyhow::Error),
}

impl ApiError {
    pub fn internal(e: impl Into<anyhow::Error>) -> Self {
        ApiError::Internal(e.into())
    }

    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::MalformedCase(_) | ApiError::BadRequest(_) => StatusCode::BAD_REQUEST,
            ApiError::InvalidCase(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::Unauthorized => StatusCode::UNAUTHORIZED,
            ApiError::Forbidden(_) => StatusCode::FORBIDDEN,
            ApiError::NoSuchJob(_) | ApiError::NotFound(_) => StatusCode::NOT_FOUND,
            ApiError::Conflict(_) => StatusCode::CONFLICT,
            ApiError::QueueFull(_) | ApiError::Busy(_) | ApiError::ShuttingDown => {
                StatusCode::SERVICE_UNAVAILABLE
            }
            ApiError::InsufficientStorage(_) => StatusCode::INSUFFICIENT_STORAGE,
            ApiError::RequestTimeout(_) => StatusCode::REQUEST_TIMEOUT,
            ApiError::Status { status, .. } => *status,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }
}

impl From<CaseError> for ApiError {
    fn from(e: CaseError) -> Self {
        match &e {
            CaseError::Json { .. } => ApiError::MalformedCase(e.errors()),
            CaseError::Invalid(_) => ApiError::InvalidCase(e.errors()),
        }
    }
}

/// The problem+json body of `status` with `detail` (no `errors`), for answers written
/// outside axum (the connection limit's 503).
pub fn problem_body(status: StatusCode, detail: &str) -> Vec<u8> {
    let problem = Problem {
        kind: "about:blank",
        title: status.canonical_reason().unwrap_or("error"),
        status: status.as_u16(),
        detail: detail.to_string(),
        errors: Vec::new(),
    };
    serde_json::to_vec(&problem).unwrap_or_default()
}

/// One entry of a problem's `errors`.
#[derive(Debug, Serialize)]
struct Pointed<'a> {
    pointer: &'a str,
    detail: &'a str,
}

/// An RFC 9457 problem details object, extended with `errors` for cases.
#[derive(Debug, Serialize)]
struct Problem<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    title: &'a str,
    status: u16,
    detail: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    errors: Vec<Pointed<'a>>,
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        if let ApiError::Internal(e) = &self {
            tracing::error!(error = format!("{e:#}"), "internal error");
        }
        let fields: &[FieldError] = match &self {
            ApiError::MalformedCase(f) | ApiError::InvalidCase(f) => f,
            _ => &[],
        };
        let detail = match fields {
            [one] => format!("{self}: {one}"),
            [] => self.to_string(),
            many => format!("{self}: {} problems", many.len()),
        };
        let problem = Problem {
            kind: "about:blank",
            title: status.canonical_reason().unwrap_or("error"),
            status: status.as_u16(),
            detail,
            errors: fields
                .iter()
                .map(|f| Pointed {
                    pointer: &f.pointer,
                    detail: &f.detail,
                })
                .collect(),
        };
        let body = serde_json::to_vec(&problem).unwrap_or_default();
        let mut response = (status, body).into_response();
        let headers = response.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        match self {
            ApiError::QueueFull(_) | ApiError::ShuttingDown => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_SECONDS));
            }
            ApiError::Busy(_) => {
                headers.insert(
                    header::RETRY_AFTER,
                    HeaderValue::from(READ_RETRY_AFTER_SECONDS),
                );
            }
            ApiError::RequestTimeout(_) => {
                headers.insert(header::CONNECTION, HeaderValue::from_static("close"));
            }
            ApiError::Unauthorized => {
                headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
            }
            _ => {}
        }
        response
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_errors_hide_their_cause() {
        let e = ApiError::internal(anyhow::anyhow!("disk /secret/path full"));
        assert_eq!(e.status(), StatusCode::INTERNAL_SERVER_ERROR);
        assert!(!e.to_string().contains("secret"));
    }

    #[test]
    fn case_errors_map_to_400_and_422() {
        let json = CaseError::Json {
            pointer: "/x".into(),
            detail: "unknown field".into(),
        };
        assert_eq!(ApiError::from(json).status(), StatusCode::BAD_REQUEST);
        let invalid = CaseError::Invalid(sph_proto::ValidationErrors(vec![FieldError::new(
            "/time/end",
            "must be > 0",
        )]));
        assert_eq!(
            ApiError::from(invalid).status(),
            StatusCode::UNPROCESSABLE_ENTITY
        );
    }
}
