//! The dashboard: the files of `server/web/assets/`, embedded into `sphd` at build time
//! (build.rs), served at `GET /` (index.html) and `GET /assets/{path}`. They hold no data, so
//! the token guard lets them through (a page must load before it can ask for the token).
//!
//! Each answer has a strong `ETag` (computed once, at build time) and answers 304 to a
//! matching `If-None-Match`. index.html is `no-cache` (revalidated every time, so a new sphd's
//! page is seen at once); the rest are `public, max-age=3600`. Every answer carries the CSP
//! below: the page may load only its own files and talk only to its own server.

use axum::extract::Path;
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;

/// What the page may load and connect to: only this server (and its WebSockets).
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; connect-src 'self' ws: wss:; \
     img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'";

/// The cache policy of index.html: always revalidated.
const INDEX_CACHE: &str = "no-cache";

/// The cache policy of every other file.
const ASSET_CACHE: &str = "public, max-age=3600";

/// The page `GET /` serves.
const INDEX: &str = "index.html";

/// One embedded file.
#[derive(Debug)]
pub struct Asset {
    /// Relative to `server/web/assets/`, with `/` separators.
    pub path: &'static str,
    pub bytes: &'static [u8],
    /// Quoted, as sent.
    pub etag: &'static str,
}

/// Every embedded file, sorted by path.
pub static ASSETS: &[Asset] = include!(concat!(env!("OUT_DIR"), "/web_assets.rs"));

/// `GET /`: index.html.
pub async fn index(headers: HeaderMap) -> Response {
    serve(ASSETS, INDEX, &headers)
}

/// `GET /assets/{*path}`.
pub async fn asset(Path(path): Path<String>, headers: HeaderMap) -> Response {
    serve(ASSETS, &path, &headers)
}

/// Whether the token guard lets `path` through: the page and its files only.
pub fn is_public(path: &str) -> bool {
    path == "/" || path.starts_with("/assets/")
}

/// The answer for `path` among `assets`: the file, 304 when the client holds it already, or
/// 404 problem+json. `path` is only ever compared with the table, never opened.
fn serve(assets: &[Asset], path: &str, headers: &HeaderMap) -> Response {
    let Ok(found) = assets.binary_search_by(|a| a.path.cmp(path)) else {
        return ApiError::NotFound(format!("no dashboard file {path:?}")).into_response();
    };
    let asset = &assets[found];
    let cache = if asset.path == INDEX {
        INDEX_CACHE
    } else {
        ASSET_CACHE
    };
    let mut response = if holds(headers, asset.etag) {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        let mut r = asset.bytes.into_response();
        r.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static(content_type(asset.path)),
        );
        r
    };
    let out = response.headers_mut();
    out.insert(header::ETAG, HeaderValue::from_static(asset.etag));
    out.insert(header::CACHE_CONTROL, HeaderValue::from_static(cache));
    out.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CONTENT_SECURITY_POLICY),
    );
    out.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    response
}

/// Whether the request's `If-None-Match` names `etag` (or is `*`). A weak `W/` tag matches
/// too: RFC 9110 §13.1.2 compares weakly for `If-None-Match`.
fn holds(headers: &HeaderMap, etag: &str) -> bool {
    headers
        .get_all(header::IF_NONE_MATCH)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .map(str::trim)
        .any(|tag| tag == "*" || tag.strip_prefix("W/").unwrap_or(tag) == etag)
}

/// The media type of a file, by its extension.
fn content_type(path: &str) -> &'static str {
    let extension = path.rsplit_once('.').map_or("", |(_, e)| e);
    match extension.to_ascii_lowercase().as_str() {
        "html" | "htm" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "json" | "map" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "wasm" => "application/wasm",
        "woff2" => "font/woff2",
        "txt" | "md" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static TEST_ASSETS: &[Asset] = &[
        Asset {
            path: "app.js",
            bytes: b"export {};",
            etag: "\"a-1\"",
        },
        Asset {
            path: "index.html",
            bytes: b"<!doctype html>",
            etag: "\"f-2\"",
        },
        Asset {
            path: "lib/LICENSE.txt",
            bytes: b"MIT",
            etag: "\"3-3\"",
        },
    ];

    fn request(if_none_match: Option<&str>) -> HeaderMap {
        let mut h = HeaderMap::new();
        if let Some(tag) = if_none_match {
            h.insert(header::IF_NONE_MATCH, HeaderValue::from_str(tag).unwrap());
        }
        h
    }

    fn header_of(r: &Response, name: header::HeaderName) -> &str {
        r.headers()[name].to_str().unwrap()
    }

    #[test]
    fn serves_files_with_their_type_and_cache_policy() {
        let index = serve(TEST_ASSETS, "index.html", &request(None));
        assert_eq!(index.status(), StatusCode::OK);
        assert_eq!(
            header_of(&index, header::CONTENT_TYPE),
            "text/html; charset=utf-8"
        );
        assert_eq!(header_of(&index, header::CACHE_CONTROL), "no-cache");
        assert_eq!(header_of(&index, header::ETAG), "\"f-2\"");
        assert_eq!(
            header_of(&index, header::CONTENT_SECURITY_POLICY),
            CONTENT_SECURITY_POLICY
        );
        let script = serve(TEST_ASSETS, "app.js", &request(None));
        assert_eq!(
            header_of(&script, header::CONTENT_TYPE),
            "text/javascript; charset=utf-8"
        );
        assert_eq!(
            header_of(&script, header::CACHE_CONTROL),
            "public, max-age=3600"
        );
        let nested = serve(TEST_ASSETS, "lib/LICENSE.txt", &request(None));
        assert_eq!(nested.status(), StatusCode::OK);
    }

    #[test]
    fn answers_304_to_a_matching_if_none_match() {
        for tag in ["\"a-1\"", "W/\"a-1\"", "\"x\", \"a-1\"", "*"] {
            let r = serve(TEST_ASSETS, "app.js", &request(Some(tag)));
            assert_eq!(r.status(), StatusCode::NOT_MODIFIED, "{tag}");
            assert_eq!(header_of(&r, header::ETAG), "\"a-1\"");
            assert_eq!(header_of(&r, header::CACHE_CONTROL), "public, max-age=3600");
            assert!(!r.headers().contains_key(header::CONTENT_TYPE));
        }
        for tag in ["\"f-2\"", "a-1", "\"a-1"] {
            let r = serve(TEST_ASSETS, "app.js", &request(Some(tag)));
            assert_eq!(r.status(), StatusCode::OK, "{tag}");
        }
    }

    #[test]
    fn unknown_files_are_404_problems() {
        for path in ["", "nope.js", "../Cargo.toml", "lib", "APP.JS", "app.js/"] {
            let r = serve(TEST_ASSETS, path, &request(None));
            assert_eq!(r.status(), StatusCode::NOT_FOUND, "{path}");
            assert_eq!(
                header_of(&r, header::CONTENT_TYPE),
                crate::error::PROBLEM_JSON
            );
        }
    }

    #[test]
    fn content_types_follow_the_extension() {
        assert_eq!(content_type("a/b.CSS"), "text/css; charset=utf-8");
        assert_eq!(content_type("x.mjs"), "text/javascript; charset=utf-8");
        assert_eq!(content_type("x.svg"), "image/svg+xml");
        assert_eq!(content_type("LICENSE"), "application/octet-stream");
    }

    #[test]
    fn the_embedded_table_is_sorted_and_tagged() {
        assert!(ASSETS.windows(2).all(|w| w[0].path < w[1].path));
        for a in ASSETS {
            assert!(
                a.etag.starts_with('"') && a.etag.ends_with('"'),
                "{}",
                a.path
            );
            assert!(HeaderValue::from_str(a.etag).is_ok());
        }
    }

    #[test]
    fn only_the_page_and_its_files_are_public() {
        assert!(is_public("/"));
        assert!(is_public("/assets/app.js"));
        for path in ["/v1/jobs", "/assets", "/index.html", "/v1/assets/x", "//"] {
            assert!(!is_public(path), "{path}");
        }
    }
}
