//! The dashboard's files as sphd serves them: every file of `server/web/assets/` embedded
//! byte for byte, caching (ETag, 304, Cache-Control), CSP, 404 problems, and the token guard
//! letting the page through while it still guards the API.

mod common;

use std::path::{Path, PathBuf};

use common::Server;
use reqwest::StatusCode;

const TOKEN: &str = "s3cret";

async fn guarded_server(dir: &Path) -> Server {
    let mut config = common::config(dir);
    config.token = Some(TOKEN.into());
    Server::start(config).await
}

fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("web/assets")
}

/// Every file under `dir` (hidden ones, which are not served, left out), relative, with `/`.
fn files(dir: &Path, root: &Path, out: &mut Vec<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        if path.is_dir() {
            files(&path, root, out);
        } else {
            let relative = path.strip_prefix(root).unwrap().to_str().unwrap();
            out.push(relative.replace('\\', "/"));
        }
    }
}

#[tokio::test]
async fn serves_every_file_without_a_token() {
    let dir = tempfile::tempdir().unwrap();
    let server = guarded_server(dir.path()).await;
    let root = assets_dir();
    let mut all = Vec::new();
    files(&root, &root, &mut all);
    assert!(all.iter().any(|f| f == "index.html"), "{all:?}");
    for file in &all {
        let r = server.get(&format!("/assets/{file}")).await;
        assert_eq!(r.status(), StatusCode::OK, "{file}");
        assert!(r.headers().contains_key("etag"), "{file}");
        let body = r.bytes().await.unwrap();
        assert_eq!(body, std::fs::read(root.join(file)).unwrap(), "{file}");
    }
    let page = server.get("/").await;
    assert_eq!(page.status(), StatusCode::OK);
    assert_eq!(page.headers()["content-type"], "text/html; charset=utf-8");
    assert_eq!(page.headers()["cache-control"], "no-cache");
    assert_eq!(
        page.headers()["content-security-policy"],
        "default-src 'self'; connect-src 'self' ws: wss:; img-src 'self' data: blob:; \
         style-src 'self' 'unsafe-inline'"
    );
    let text = page.text().await.unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(root.join("index.html")).unwrap()
    );
    let head = server
        .http
        .head(server.url("/assets/style.css"))
        .send()
        .await
        .unwrap();
    assert_eq!(head.status(), StatusCode::OK);
    assert_eq!(head.headers()["content-type"], "text/css; charset=utf-8");
    server.stop().await;
}

#[tokio::test]
async fn revalidates_with_the_etag() {
    let dir = tempfile::tempdir().unwrap();
    let server = guarded_server(dir.path()).await;
    for (path, cache) in [
        ("/", "no-cache"),
        ("/assets/style.css", "public, max-age=3600"),
    ] {
        let first = server.get(path).await;
        assert_eq!(first.headers()["cache-control"], cache, "{path}");
        let etag = first.headers()["etag"].to_str().unwrap().to_string();
        assert!(etag.starts_with('"') && etag.ends_with('"'), "{etag}");
        let again = server.get(path).await;
        assert_eq!(again.headers()["etag"], etag.as_str(), "computed once");
        let cached = server
            .http
            .get(server.url(path))
            .header("if-none-match", &etag)
            .send()
            .await
            .unwrap();
        assert_eq!(cached.status(), StatusCode::NOT_MODIFIED, "{path}");
        assert_eq!(cached.headers()["etag"], etag.as_str());
        assert_eq!(cached.headers()["cache-control"], cache);
        assert!(cached.bytes().await.unwrap().is_empty());
        let stale = server
            .http
            .get(server.url(path))
            .header("if-none-match", "\"0-0000000000000000\"")
            .send()
            .await
            .unwrap();
        assert_eq!(stale.status(), StatusCode::OK, "{path}");
    }
    server.stop().await;
}

#[tokio::test]
async fn unknown_files_are_404_problems() {
    let dir = tempfile::tempdir().unwrap();
    let server = guarded_server(dir.path()).await;
    for path in [
        "/assets/nope.js",
        "/assets/vendor%2F..%2F..%2F..%2FCargo.toml",
        "/assets/vendor",
    ] {
        let r = server.get(path).await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND, "{path}");
        assert_eq!(r.headers()["content-type"], "application/problem+json");
        let problem: serde_json::Value = r.json().await.unwrap();
        assert_eq!(problem["status"], 404, "{problem}");
    }
    server.stop().await;
}

#[tokio::test]
async fn the_api_stays_guarded() {
    let dir = tempfile::tempdir().unwrap();
    let server = guarded_server(dir.path()).await;
    for path in ["/v1/jobs", "/v1/schema/case", "/index.html", "/v1/assets/x"] {
        let r = server.get(path).await;
        assert_eq!(r.status(), StatusCode::UNAUTHORIZED, "{path}");
    }
    assert_eq!(
        server.get_as("/v1/jobs", TOKEN).await.status(),
        StatusCode::OK
    );
    let post = server.http.post(server.url("/")).send().await.unwrap();
    assert_eq!(
        post.status(),
        StatusCode::UNAUTHORIZED,
        "only reads of the page are open"
    );
    let post = server
        .http
        .post(server.url("/assets/style.css"))
        .bearer_auth(TOKEN)
        .send()
        .await
        .unwrap();
    assert_eq!(post.status(), StatusCode::METHOD_NOT_ALLOWED);
    assert_eq!(post.headers()["content-type"], "application/problem+json");
    server.stop().await;
}
