//! A blocking client of the `sphd` REST API. Server errors (RFC 9457 problem+json) become one
//! readable line with the field pointers.

use std::path::Path;

use sph_proto::{JobInfo, JobList, NodeList};

/// Why a request failed.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("cannot reach the server at {url}: {reason}")]
    Connect { url: String, reason: String },
    #[error("{0}")]
    Problem(String),
    #[error("{0}")]
    Other(String),
}

/// The server at a base URL, with an optional bearer token.
#[derive(Debug, Clone)]
pub struct Api {
    base: url::Url,
    token: Option<String>,
    http: reqwest::blocking::Client,
}

impl Api {
    pub fn new(base: &str, token: Option<String>) -> Result<Self, ApiError> {
        let base = url::Url::parse(base)
            .map_err(|e| ApiError::Other(format!("invalid server URL {base:?}: {e}")))?;
        let http = reqwest::blocking::Client::builder()
            .timeout(None)
            .build()
            .map_err(|e| ApiError::Other(e.to_string()))?;
        Ok(Api { base, token, http })
    }

    fn url(&self, path: &str) -> url::Url {
        let mut u = self.base.clone();
        u.set_path(path);
        u
    }

    /// The WebSocket URL of `path` (`http` → `ws`, `https` → `wss`), with `query`.
    pub fn ws_url(&self, path: &str, query: &str) -> String {
        let mut u = self.url(path);
        let scheme = if u.scheme() == "https" { "wss" } else { "ws" };
        let _ = u.set_scheme(scheme);
        if !query.is_empty() {
            u.set_query(Some(query));
        }
        u.to_string()
    }

    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    fn send(
        &self,
        req: reqwest::blocking::RequestBuilder,
    ) -> Result<reqwest::blocking::Response, ApiError> {
        let req = match &self.token {
            Some(t) => req.bearer_auth(t),
            None => req,
        };
        let resp = req.send().map_err(|e| ApiError::Connect {
            url: self.base.to_string(),
            reason: e.to_string(),
        })?;
        if resp.status().is_success() {
            return Ok(resp);
        }
        let status = resp.status();
        let body = resp.text().unwrap_or_default();
        Err(ApiError::Problem(problem_line(status.as_u16(), &body)))
    }

    fn json<T: serde::de::DeserializeOwned>(
        &self,
        resp: reqwest::blocking::Response,
    ) -> Result<T, ApiError> {
        resp.json()
            .map_err(|e| ApiError::Other(format!("unexpected answer from the server: {e}")))
    }

    pub fn submit(&self, case_json: &str) -> Result<JobInfo, ApiError> {
        let req = self
            .http
            .post(self.url("/v1/jobs"))
            .header("content-type", "application/json")
            .body(case_json.to_owned());
        let resp = self.send(req)?;
        self.json(resp)
    }

    pub fn list(&self, limit: usize, cursor: Option<&str>) -> Result<JobList, ApiError> {
        let mut req = self
            .http
            .get(self.url("/v1/jobs"))
            .query(&[("limit", limit.to_string())]);
        if let Some(c) = cursor {
            req = req.query(&[("cursor", c)]);
        }
        let resp = self.send(req)?;
        self.json(resp)
    }

    pub fn status(&self, id: &str) -> Result<JobInfo, ApiError> {
        let resp = self.send(self.http.get(self.url(&format!("/v1/jobs/{id}"))))?;
        self.json(resp)
    }

    /// `POST /v1/jobs/{id}/continue`.
    pub fn continue_job(&self, id: &str, end: Option<f64>) -> Result<JobInfo, ApiError> {
        let body = match end {
            Some(end) => serde_json::json!({ "end": end }).to_string(),
            None => String::new(),
        };
        let req = self
            .http
            .post(self.url(&format!("/v1/jobs/{id}/continue")))
            .header("content-type", "application/json")
            .body(body);
        let resp = self.send(req)?;
        self.json(resp)
    }

    pub fn cancel(&self, id: &str) -> Result<(), ApiError> {
        self.send(self.http.post(self.url(&format!("/v1/jobs/{id}/cancel"))))?;
        Ok(())
    }

    pub fn delete(&self, id: &str) -> Result<(), ApiError> {
        self.send(self.http.delete(self.url(&format!("/v1/jobs/{id}"))))?;
        Ok(())
    }

    /// `GET /v1/nodes`: the cluster's live nodes, or a standalone server itself.
    pub fn nodes(&self) -> Result<NodeList, ApiError> {
        let resp = self.send(self.http.get(self.url("/v1/nodes")))?;
        self.json(resp)
    }

    /// Downloads the job's MCAP recording to `out`; returns the bytes written.
    pub fn download(&self, id: &str, out: &Path) -> Result<u64, ApiError> {
        let mut resp = self.send(self.http.get(self.url(&format!("/v1/jobs/{id}/recording"))))?;
        let tmp = out.with_extension("mcap.download");
        let mut file = std::fs::File::create(&tmp)
            .map_err(|e| ApiError::Other(format!("{}: {e}", tmp.display())))?;
        let n = resp
            .copy_to(&mut file)
            .map_err(|e| ApiError::Other(format!("download interrupted: {e}")))?;
        std::fs::rename(&tmp, out)
            .map_err(|e| ApiError::Other(format!("{}: {e}", out.display())))?;
        Ok(n)
    }
}

/// The token in `path` (surrounding whitespace, such as the final newline, ignored).
pub fn read_token_file(path: &Path) -> Result<String, ApiError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ApiError::Other(format!("--token-file {}: {e}", path.display())))?;
    let token = text.trim();
    if token.is_empty() {
        return Err(ApiError::Other(format!(
            "--token-file {}: the file holds no token",
            path.display()
        )));
    }
    Ok(token.to_string())
}

/// One line from a problem+json body: `422 Unprocessable Entity: /pointer: detail; …`.
pub fn problem_line(status: u16, body: &str) -> String {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(body) else {
        let text = body.trim();
        return if text.is_empty() {
            format!("server answered {status}")
        } else {
            format!("server answered {status}: {text}")
        };
    };
    let title = v["title"].as_str().unwrap_or("error");
    let mut parts = vec![];
    if let Some(errors) = v["errors"].as_array() {
        for e in errors {
            parts.push(format!(
                "{}: {}",
                e["pointer"].as_str().unwrap_or(""),
                e["detail"].as_str().unwrap_or("")
            ));
        }
    }
    if parts.is_empty() {
        if let Some(d) = v["detail"].as_str() {
            parts.push(d.to_string());
        }
    }
    if parts.is_empty() {
        format!("{status} {title}")
    } else {
        format!("{status} {title}: {}", parts.join("; "))
    }
}
