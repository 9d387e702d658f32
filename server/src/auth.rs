//! Bearer tokens. With a token configured, every request but `GET /v1/health`, the dashboard's
//! files (`GET /` and `/assets/…`, which hold no data: [`crate::web`]) and `OPTIONS` (which
//! answers 405 and shows nothing) must carry it: changes need the token, reads the token
//! or the read-only token, unless `--public-read` leaves reads open. Tokens are compared in
//! constant time.
//!
//! The token travels in `Authorization: Bearer TOKEN` (the scheme is case-insensitive, RFC
//! 7235). A WebSocket client that cannot set headers (a browser) offers it as a subprotocol
//! instead, `Sec-WebSocket-Protocol: sph.v1, bearer.TOKEN`, and the server answers `sph.v1`;
//! tokens never go in the URL, which logs keep. The field's surrounding whitespace is not part
//! of its value (RFC 9110 §5.5: the HTTP parser strips it); inside the value the token is one
//! run of token characters, so `Bearer TOKEN x` or a tab after the token is refused.

use std::path::Path;
use std::sync::Arc;

use anyhow::Context;
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, Method};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use subtle::ConstantTimeEq;

use crate::config::Config;
use crate::error::ApiError;
use crate::state::AppState;

/// The WebSocket subprotocol of the stream messages, which the server answers with.
pub const SUBPROTOCOL: &str = "sph.v1";

/// The prefix of the subprotocol that carries a token: `bearer.TOKEN`.
pub const BEARER_PROTOCOL: &str = "bearer.";

/// The one API path open to anyone.
const HEALTH: &str = "/v1/health";

/// A token, never printed.
#[derive(Clone)]
struct Secret(Arc<str>);

impl std::fmt::Debug for Secret {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Secret(…)")
    }
}

impl Secret {
    fn matches(&self, given: &str) -> bool {
        // Constant time in the token's content (its length is not secret).
        given.as_bytes().ct_eq(self.0.as_bytes()).into()
    }
}

/// Who may do what.
#[derive(Debug, Clone, Default)]
pub struct Auth {
    /// Allows everything; `None`: no authentication at all.
    token: Option<Secret>,
    /// Allows reads only.
    read_token: Option<Secret>,
    /// Reads need no token.
    public_read: bool,
}

/// What a request needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Access {
    Open,
    Read,
    Write,
}

impl Auth {
    /// No authentication: everything is open.
    pub fn open() -> Auth {
        Auth::default()
    }

    /// The tokens of `config`, read from their files if so given, checked: an empty token, a
    /// token with characters that cannot travel in both the header and the subprotocol, or a
    /// read token or `--public-read` without a token are start-up errors.
    pub fn from_config(config: &Config) -> anyhow::Result<Auth> {
        let token = secret(
            "--token",
            config.token.as_deref(),
            config.token_file.as_deref(),
        )?;
        let read_token = secret(
            "--read-token",
            config.read_token.as_deref(),
            config.read_token_file.as_deref(),
        )?;
        if token.is_none() {
            anyhow::ensure!(
                read_token.is_none(),
                "--read-token needs --token (or --token-file): without one everything is open"
            );
            anyhow::ensure!(
                !config.public_read,
                "--public-read needs --token (or --token-file): without one everything is open"
            );
        }
        if let (Some(t), Some(r)) = (&token, &read_token) {
            anyhow::ensure!(t.0 != r.0, "--read-token must differ from --token");
        }
        Ok(Auth {
            token,
            read_token,
            public_read: config.public_read,
        })
    }

    /// Whether any token is required.
    pub fn enabled(&self) -> bool {
        self.token.is_some()
    }

    /// `Ok` when `given` (the request's token, if any) allows `access`; 401 without a valid
    /// token, 403 for a read-only token on a change.
    fn check(&self, access: Access, given: Option<&str>) -> Result<(), ApiError> {
        let Some(token) = &self.token else {
            return Ok(());
        };
        match access {
            Access::Open => return Ok(()),
            Access::Read if self.public_read => return Ok(()),
            _ => {}
        }
        let Some(given) = given else {
            return Err(ApiError::Unauthorized);
        };
        if token.matches(given) {
            return Ok(());
        }
        if self.read_token.as_ref().is_some_and(|r| r.matches(given)) {
            return match access {
                Access::Write => Err(ApiError::Forbidden("this token allows reads only".into())),
                _ => Ok(()),
            };
        }
        Err(ApiError::Unauthorized)
    }
}

/// The token given directly or in a file, checked.
fn secret(flag: &str, given: Option<&str>, file: Option<&Path>) -> anyhow::Result<Option<Secret>> {
    let (value, from) = match (given, file) {
        (Some(v), _) => (v.to_string(), flag.to_string()),
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{flag}-file: reading {}", path.display()))?;
            (
                text.trim().to_string(),
                format!("{flag}-file {}", path.display()),
            )
        }
        (None, None) => return Ok(None),
    };
    anyhow::ensure!(
        !value.is_empty(),
        "{from}: the token is empty (leave the option out to run without authentication)"
    );
    if let Some(bad) = value.chars().find(|&c| !is_token_char(c)) {
        anyhow::bail!(
            "{from}: the token holds {bad:?}; use letters, digits and - . _ ~ + only \
             (e.g. `openssl rand -hex 32`), so that it fits an Authorization header and a \
             WebSocket subprotocol alike"
        );
    }
    Ok(Some(Secret(Arc::from(value))))
}

/// Characters allowed in a token: both RFC 6750's b64token and RFC 9110's tchar.
fn is_token_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '-' | '.' | '_' | '~' | '+')
}

/// What `method` on `path` needs.
fn access(method: &Method, path: &str) -> Access {
    let read = matches!(*method, Method::GET | Method::HEAD);
    if path == HEALTH || *method == Method::OPTIONS || (read && crate::web::is_public(path)) {
        Access::Open
    } else if read {
        Access::Read
    } else {
        Access::Write
    }
}

/// Middleware: 401/403 (problem+json) for a request without a token that allows it.
pub async fn require_token(
    State(state): State<AppState>,
    request: Request,
    next: Next,
) -> Response {
    let needs = access(request.method(), request.uri().path());
    match state.auth.check(needs, given_token(request.headers())) {
        Ok(()) => next.run(request).await,
        Err(e) => e.into_response(),
    }
}

/// The request's token: its `Authorization: Bearer` header, or else a `bearer.TOKEN`
/// WebSocket subprotocol. A malformed `Authorization` counts as no token.
fn given_token(headers: &HeaderMap) -> Option<&str> {
    if let Some(value) = headers.get(header::AUTHORIZATION) {
        return value.to_str().ok().and_then(bearer);
    }
    headers
        .get_all(header::SEC_WEBSOCKET_PROTOCOL)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .find_map(|p| p.trim().strip_prefix(BEARER_PROTOCOL))
        .filter(|t| !t.is_empty() && t.chars().all(is_token_char))
}

/// The token of an `Authorization: Bearer …` value (the scheme is case-insensitive; one or
/// more spaces after it; then only token characters, nothing after them).
fn bearer(value: &str) -> Option<&str> {
    let (scheme, rest) = value.split_once(' ')?;
    let token = rest.trim_start_matches(' ');
    (scheme.eq_ignore_ascii_case("bearer") && !token.is_empty() && token.chars().all(is_token_char))
        .then_some(token)
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;
    use clap::Parser;

    #[test]
    fn parses_bearer_values() {
        assert_eq!(bearer("Bearer abc"), Some("abc"));
        assert_eq!(bearer("bearer  abc"), Some("abc"));
        assert_eq!(
            bearer("Bearer abc "),
            None,
            "a trailing space is not the token's"
        );
        assert_eq!(bearer("Bearer abc\t"), None);
        assert_eq!(bearer("Bearer abc def"), None);
        assert_eq!(bearer("Basic abc"), None);
        assert_eq!(bearer("Bearer"), None);
        assert_eq!(bearer("Bearer "), None);
    }

    #[test]
    fn reads_the_subprotocol_when_there_is_no_header() {
        let mut headers = HeaderMap::new();
        headers.insert(
            header::SEC_WEBSOCKET_PROTOCOL,
            HeaderValue::from_static("sph.v1, bearer.s3cret"),
        );
        assert_eq!(given_token(&headers), Some("s3cret"));
        headers.insert(
            header::SEC_WEBSOCKET_PROTOCOL,
            HeaderValue::from_static("sph.v1, bearer."),
        );
        assert_eq!(given_token(&headers), None);
        headers.insert(header::AUTHORIZATION, HeaderValue::from_static("Bearer x"));
        assert_eq!(given_token(&headers), Some("x"), "the header comes first");
    }

    #[test]
    fn compares_tokens() {
        let s = Secret(Arc::from("s3cret"));
        assert!(s.matches("s3cret"));
        assert!(!s.matches("s3cres"));
        assert!(!s.matches("s3"));
        assert_eq!(format!("{s:?}"), "Secret(…)");
    }

    fn auth(args: &[&str]) -> anyhow::Result<Auth> {
        let mut all = vec!["sphd"];
        all.extend_from_slice(args);
        Auth::from_config(&Config::parse_from(all))
    }

    #[test]
    fn tokens_are_checked_at_start_up() {
        assert!(!auth(&[]).unwrap().enabled());
        let empty = auth(&["--token", ""]).unwrap_err().to_string();
        assert!(
            empty.contains("--token") && empty.contains("empty"),
            "{empty}"
        );
        let spaced = auth(&["--token", "s3cret "]).unwrap_err().to_string();
        assert!(spaced.contains("' '"), "{spaced}");
        assert!(auth(&["--read-token", "r"]).is_err());
        assert!(auth(&["--public-read"]).is_err());
        assert!(auth(&["--token", "t", "--read-token", "t"]).is_err());
        assert!(auth(&["--token", "t", "--read-token", "r", "--public-read"]).is_ok());

        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("token");
        std::fs::write(&file, "from-file\n").unwrap();
        let a = auth(&["--token-file", file.to_str().unwrap()]).unwrap();
        assert!(a.check(Access::Write, Some("from-file")).is_ok());
        std::fs::write(&file, "\n").unwrap();
        assert!(auth(&["--token-file", file.to_str().unwrap()]).is_err());
        let missing = dir.path().join("none");
        assert!(auth(&["--token-file", missing.to_str().unwrap()]).is_err());
    }

    #[test]
    fn who_may_do_what() {
        let a = auth(&["--token", "w", "--read-token", "r"]).unwrap();
        assert!(a.check(Access::Open, None).is_ok());
        for access in [Access::Read, Access::Write] {
            assert!(matches!(a.check(access, None), Err(ApiError::Unauthorized)));
            assert!(matches!(
                a.check(access, Some("x")),
                Err(ApiError::Unauthorized)
            ));
            assert!(a.check(access, Some("w")).is_ok());
        }
        assert!(a.check(Access::Read, Some("r")).is_ok());
        assert!(matches!(
            a.check(Access::Write, Some("r")),
            Err(ApiError::Forbidden(_))
        ));
        let public = auth(&["--token", "w", "--public-read"]).unwrap();
        assert!(public.check(Access::Read, None).is_ok());
        assert!(public.check(Access::Write, None).is_err());
        assert_eq!(access(&Method::GET, "/v1/health"), Access::Open);
        assert_eq!(access(&Method::GET, "/v1/jobs"), Access::Read);
        assert_eq!(access(&Method::HEAD, "/v1/jobs"), Access::Read);
        assert_eq!(access(&Method::DELETE, "/v1/jobs/x"), Access::Write);
        assert_eq!(access(&Method::GET, "/"), Access::Open);
        assert_eq!(access(&Method::HEAD, "/assets/app.js"), Access::Open);
        assert_eq!(access(&Method::POST, "/"), Access::Write);
        assert_eq!(access(&Method::GET, "/v1/assets/x"), Access::Read);
    }
}
