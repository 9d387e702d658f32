//! `GET /v1/jobs/{id}/export`'s refusals through a real server: a bad `format` (400, named),
//! a job still running (409), an unknown job (404), an unknown parameter (400); and a
//! finished job's archive as zip. (client/tests/export.rs checks its entries against
//! `sph export`'s files byte for byte.)

mod common;

use common::{case_until, config, Server, SMALL_CASE};
use reqwest::StatusCode;

async fn problem(server: &Server, path: &str, status: StatusCode) -> String {
    let r = server.get(path).await;
    assert_eq!(r.status(), status, "{path}");
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let body: serde_json::Value = r.json().await.unwrap();
    body["detail"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn export_refuses_bad_formats_unfinished_and_unknown_jobs() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let running = server.submit(&case_until(1e3)).await;
    server
        .wait_until(&running.id, |j| j.status.as_str() == "running")
        .await;
    let detail = problem(
        &server,
        &format!("/v1/jobs/{}/export", running.id),
        StatusCode::CONFLICT,
    )
    .await;
    assert!(detail.contains("running"), "{detail}");
    server.cancel(&running.id).await;

    let done = server.submit(SMALL_CASE).await;
    server.wait_finished(&done.id).await;
    let path = |query: &str| format!("/v1/jobs/{}/export{query}", done.id);
    let detail = problem(&server, &path("?format=vtk"), StatusCode::BAD_REQUEST).await;
    assert!(
        detail.contains("format") && detail.contains("\"vtk\""),
        "{detail}"
    );
    let detail = problem(&server, &path("?fromat=vtp"), StatusCode::BAD_REQUEST).await;
    assert!(detail.contains("fromat"), "{detail}");
    problem(
        &server,
        "/v1/jobs/00000000000000000000000000/export",
        StatusCode::NOT_FOUND,
    )
    .await;

    for query in ["", "?format=vtu"] {
        let r = server.get(&path(query)).await;
        assert_eq!(r.status(), StatusCode::OK);
        assert_eq!(r.headers()["content-type"], "application/zip");
        let length: usize = r.headers()["content-length"]
            .to_str()
            .unwrap()
            .parse()
            .unwrap();
        let bytes = r.bytes().await.unwrap();
        assert_eq!(bytes.len(), length);
        assert!(bytes.starts_with(b"PK\x03\x04"), "a zip archive");
    }
    server.stop().await;
}
