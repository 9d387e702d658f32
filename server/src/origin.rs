//! Cross-site request forgery: a web page on another site can make a visitor's browser send
//! requests to a `sphd` the browser reaches (one on the visitor's own machine, open without a
//! token, most of all). A "simple" cross-origin POST — `text/plain`, or no body, as
//! `/cancel` takes — is sent without a CORS preflight, so the page could submit or cancel jobs.
//! Browsers name the page's origin in `Origin` on every such request (Fetch standard), and
//! clients outside a browser (the CLI, curl, scripts) send none. So a request that changes
//! something, or opens a WebSocket, is refused (403) when its `Origin` is not the server's own,
//! as `Host` names it; pages served by `sphd` itself are of its own origin.

use axum::extract::Request;
use axum::http::{header, HeaderMap, Method};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;

/// Middleware: 403 for a cross-origin change or WebSocket.
pub async fn same_origin(request: Request, next: Next) -> Response {
    let guarded = !matches!(
        *request.method(),
        Method::GET | Method::HEAD | Method::OPTIONS
    ) || request.headers().contains_key(header::UPGRADE);
    if guarded {
        if let Some(origin) = foreign_origin(request.headers()) {
            return ApiError::Forbidden(format!(
                "cross-origin request from {origin} refused: a page of another site may not \
                 change jobs or open streams here"
            ))
            .into_response();
        }
    }
    next.run(request).await
}

/// The request's `Origin` when it is present and is not `http(s)://HOST` for its own `Host`.
fn foreign_origin(headers: &HeaderMap) -> Option<String> {
    let origin = headers.get(header::ORIGIN)?;
    let origin = String::from_utf8_lossy(origin.as_bytes()).into_owned();
    let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
    let authority = origin
        .strip_prefix("http://")
        .or_else(|| origin.strip_prefix("https://"));
    match (authority, host) {
        (Some(authority), Some(host)) if authority.eq_ignore_ascii_case(host) => None,
        _ => Some(origin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn headers(origin: Option<&str>, host: &str) -> HeaderMap {
        let mut h = HeaderMap::new();
        h.insert(header::HOST, HeaderValue::from_str(host).unwrap());
        if let Some(o) = origin {
            h.insert(header::ORIGIN, HeaderValue::from_str(o).unwrap());
        }
        h
    }

    #[test]
    fn only_other_origins_are_foreign() {
        assert_eq!(foreign_origin(&headers(None, "127.0.0.1:8080")), None);
        assert_eq!(
            foreign_origin(&headers(Some("http://127.0.0.1:8080"), "127.0.0.1:8080")),
            None
        );
        assert_eq!(
            foreign_origin(&headers(Some("https://SPH.example.org"), "sph.example.org")),
            None
        );
        for other in [
            "http://evil.example",
            "http://127.0.0.1:8081",
            "null",
            "file://",
            "http://127.0.0.1:8080.evil.example",
        ] {
            assert_eq!(
                foreign_origin(&headers(Some(other), "127.0.0.1:8080")).as_deref(),
                Some(other)
            );
        }
    }
}
