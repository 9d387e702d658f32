//! The REST contract through a real server: submit and run, bad input, cancel, the queue,
//! the token, pagination.

mod common;

use common::{case_until, config, Server, SMALL_CASE};
use reqwest::StatusCode;
use serde_json::Value;
use sph_proto::{JobInfo, JobList, JobStatus, StreamMessage};

fn problem_of(r: &reqwest::Response) {
    assert_eq!(r.headers()["content-type"], "application/problem+json");
}

#[tokio::test]
async fn a_small_case_runs_to_success_and_serves_its_data() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .body(SMALL_CASE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let location = r.headers()["location"].to_str().unwrap().to_string();
    let job: JobInfo = r.json().await.unwrap();
    assert_eq!(location, format!("/v1/jobs/{}", job.id));
    assert_eq!(
        (job.status, job.name.as_str()),
        (JobStatus::Queued, "small_1d")
    );
    assert_eq!((job.particles, job.t_end), (200, 0.3));

    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Succeeded, "{done:?}");
    assert!(done.step > 100 && done.started.is_some() && done.finished.is_some());
    assert!((done.t - 0.3).abs() < 1e-9);

    let diagnostics = server.diagnostics(&job.id).await;
    assert_eq!(
        common::steps(&diagnostics),
        (0..=done.step).collect::<Vec<_>>()
    );
    assert!(diagnostics
        .iter()
        .all(|m| matches!(m, StreamMessage::Diagnostics(d) if d.total_energy.is_finite())));

    let recording = server.url(&format!("/v1/jobs/{}/recording", job.id));
    let r = server.http.get(&recording).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()["content-type"], "application/x-mcap");
    let whole = r.bytes().await.unwrap();
    assert!(whole.starts_with(b"\x89MCAP0\r\n"));
    let r = server
        .http
        .get(&recording)
        .header("range", "bytes=1-4")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::PARTIAL_CONTENT);
    // Foxglove's web app (the dashboard's "open in Foxglove") may read it by ranges.
    assert_eq!(
        r.headers()["access-control-allow-origin"],
        "https://app.foxglove.dev"
    );
    assert!(r.headers()["access-control-expose-headers"]
        .to_str()
        .unwrap()
        .contains("Content-Range"));
    assert_eq!(&r.bytes().await.unwrap()[..], &whole[1..5]);

    let list = server.list().await;
    assert_eq!(list.jobs, [done]);
    let r = server.get("/v1/schema/case").await;
    let schema: Value = r.json().await.unwrap();
    assert!(schema["properties"]["dimension"].is_object(), "{schema}");
    server.stop().await;
}

#[tokio::test]
async fn bad_input_is_refused_with_problem_details() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.max_body = 4096;
    let server = Server::start(cfg).await;
    let post = |body: String| server.http.post(server.url("/v1/jobs")).body(body).send();

    let r = post("{ not json".into()).await.unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    problem_of(&r);
    let r = post(SMALL_CASE.replace(r#""dimension""#, r#""dimensions""#))
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);

    let r = post(case_until(-1.0)).await.unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    problem_of(&r);
    let problem: Value = r.json().await.unwrap();
    assert_eq!(problem["status"], 422);
    assert_eq!(problem["errors"][0]["pointer"], "/time/end", "{problem}");
    assert!(problem["errors"][0]["detail"].is_string());

    let r = post(format!("{SMALL_CASE}{}", " ".repeat(5000)))
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::PAYLOAD_TOO_LARGE);
    problem_of(&r);

    let unknown = sph_server::ids::new_id();
    for path in [
        format!("/v1/jobs/{unknown}"),
        format!("/v1/jobs/{unknown}/diagnostics"),
        format!("/v1/jobs/{unknown}/recording"),
        "/v1/jobs/..%2F..%2Fetc".to_string(),
        "/v1/nothing".to_string(),
    ] {
        let r = server.get(&path).await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND, "{path}");
        problem_of(&r);
    }
    let r = server.cancel(&unknown).await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    let r = server.get("/v1/jobs?limit=0").await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);

    let job = server.submit(SMALL_CASE).await;
    server.wait_finished(&job.id).await;
    let r = server.cancel(&job.id).await;
    assert_eq!(r.status(), StatusCode::CONFLICT);
    problem_of(&r);
    let url = server.url(&format!("/v1/jobs/{}", job.id));
    assert_eq!(
        server.http.delete(&url).send().await.unwrap().status(),
        StatusCode::NO_CONTENT
    );
    assert_eq!(
        server.http.get(&url).send().await.unwrap().status(),
        StatusCode::NOT_FOUND
    );
    assert!(!data.path().join("jobs").join(&job.id).exists());
    server.stop().await;
}

#[tokio::test]
async fn a_running_job_is_cancelled_and_its_recording_finished() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(&case_until(1000.0)).await;
    server
        .wait_until(&job.id, |j| j.status == JobStatus::Running && j.step > 20)
        .await;
    let r = server.cancel(&job.id).await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let done = server.wait_finished(&job.id).await;
    assert_eq!(done.status, JobStatus::Cancelled, "{done:?}");
    let r = server.cancel(&job.id).await;
    assert_eq!(r.status(), StatusCode::CONFLICT);

    let r = server.get(&format!("/v1/jobs/{}/recording", job.id)).await;
    assert_eq!(r.status(), StatusCode::OK);
    let (messages, closed) =
        common::watch(&server.ws(&format!("/v1/jobs/{}/stream", job.id))).await;
    assert!(closed);
    assert_eq!(common::final_status(&messages), JobStatus::Cancelled);
    let steps = common::steps(&messages);
    assert_eq!(steps, (0..=*steps.last().unwrap()).collect::<Vec<_>>());
    assert!(steps.len() > 20);
    server.stop().await;
}

#[tokio::test]
async fn a_full_queue_answers_503_with_retry_after() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.max_jobs = 1;
    cfg.queue = 1;
    let server = Server::start(cfg).await;
    let long = case_until(1000.0);
    let running = server.submit(&long).await;
    let queued = server.submit(&long).await;
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .body(long.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::SERVICE_UNAVAILABLE);
    assert!(
        r.headers()["retry-after"]
            .to_str()
            .unwrap()
            .parse::<u32>()
            .unwrap()
            > 0
    );
    problem_of(&r);

    server
        .wait_until(&running.id, |j| j.status == JobStatus::Running)
        .await;
    assert_eq!(server.job(&queued.id).await.status, JobStatus::Queued);
    let url = server.url(&format!("/v1/jobs/{}", running.id));
    assert_eq!(
        server.http.delete(&url).send().await.unwrap().status(),
        StatusCode::CONFLICT
    );

    // Cancelling the queued job frees its place at once.
    let r = server.cancel(&queued.id).await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let cancelled: JobInfo = r.json().await.unwrap();
    assert_eq!(cancelled.status, JobStatus::Cancelled);
    let third = server.submit(&long).await;
    for id in [&running.id, &third.id] {
        assert_eq!(server.cancel(id).await.status(), StatusCode::ACCEPTED);
        assert_eq!(server.wait_finished(id).await.status, JobStatus::Cancelled);
    }
    server.stop().await;
}

#[tokio::test]
async fn a_token_guards_every_endpoint_but_health() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.token = Some("s3cret".into());
    let server = Server::start(cfg).await;
    let post = || server.http.post(server.url("/v1/jobs")).body(SMALL_CASE);
    let r = post().send().await.unwrap();
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    assert_eq!(r.headers()["www-authenticate"], "Bearer");
    problem_of(&r);
    let r = post().bearer_auth("s3cres").send().await.unwrap();
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    let r = post().bearer_auth("s3cret").send().await.unwrap();
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let job: JobInfo = r.json().await.unwrap();
    let id = &job.id;

    // Reads need the token too; the health check does not.
    let reads = [
        "/v1/jobs".to_string(),
        format!("/v1/jobs/{id}"),
        format!("/v1/jobs/{id}/diagnostics"),
        format!("/v1/jobs/{id}/recording"),
        "/v1/schema/case".to_string(),
    ];
    for path in &reads {
        let r = server.get(path).await;
        assert_eq!(r.status(), StatusCode::UNAUTHORIZED, "{path}");
        problem_of(&r);
    }
    let health = server.http.get(server.url("/v1/health")).send().await;
    assert_eq!(health.unwrap().status(), StatusCode::OK);
    let get = |path: &str, value: &str| {
        server
            .http
            .get(server.url(path))
            .header("authorization", value.to_string())
            .send()
    };
    let path = format!("/v1/jobs/{id}");
    // The scheme is case-insensitive; whitespace around the field value is not part of it
    // (the HTTP parser drops it, RFC 9110 §5.5); anything else after the token is refused.
    for (value, expected) in [
        ("Bearer s3cret", StatusCode::OK),
        ("bearer s3cret", StatusCode::OK),
        ("Bearer s3cret ", StatusCode::OK),
        ("Bearer s3cret x", StatusCode::UNAUTHORIZED),
        ("Bearer s3cret\tx", StatusCode::UNAUTHORIZED),
        ("Bearer s3cre", StatusCode::UNAUTHORIZED),
        ("Basic s3cret", StatusCode::UNAUTHORIZED),
    ] {
        assert_eq!(
            get(&path, value).await.unwrap().status(),
            expected,
            "{value:?}"
        );
    }

    // A WebSocket without the token is refused; with it, as a header or as the subprotocol
    // `bearer.TOKEN` beside `sph.v1`, it streams and the server answers `sph.v1`.
    let stream = server.ws(&format!("/v1/jobs/{id}/stream"));
    let refused = tokio_tungstenite::connect_async(stream.as_str()).await;
    match refused {
        Err(tokio_tungstenite::tungstenite::Error::Http(r)) => {
            assert_eq!(r.status(), StatusCode::UNAUTHORIZED.as_u16())
        }
        other => panic!("a WebSocket without a token got {other:?}"),
    }
    let wrong = common::ws_request(
        &stream,
        &[("sec-websocket-protocol", "sph.v1, bearer.nope")],
    );
    assert!(tokio_tungstenite::connect_async(wrong).await.is_err());
    let offered = common::ws_request(
        &stream,
        &[("sec-websocket-protocol", "sph.v1, bearer.s3cret")],
    );
    let (ws, response) = tokio_tungstenite::connect_async(offered).await.unwrap();
    assert_eq!(response.headers()["sec-websocket-protocol"], "sph.v1");
    let (messages, closed) = common::read_socket(ws).await;
    assert!(closed);
    assert_eq!(common::final_status(&messages), JobStatus::Succeeded);
    let header = common::ws_request(&stream, &[("authorization", "Bearer s3cret")]);
    let (ws, _) = tokio_tungstenite::connect_async(header).await.unwrap();
    assert_eq!(
        common::final_status(&common::read_socket(ws).await.0),
        JobStatus::Succeeded
    );

    assert_eq!(server.cancel(id).await.status(), StatusCode::UNAUTHORIZED);
    let url = server.url(&format!("/v1/jobs/{id}"));
    let r = server
        .http
        .delete(&url)
        .bearer_auth("s3cret")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    server.stop().await;
}

#[tokio::test]
async fn a_read_token_reads_and_public_read_opens_reads() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.token = Some("w".into());
    cfg.read_token = Some("r".into());
    let server = Server::start(cfg).await;
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .bearer_auth("r")
        .body(SMALL_CASE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::FORBIDDEN);
    problem_of(&r);
    let r = server.get_as("/v1/jobs", "r").await;
    assert_eq!(r.status(), StatusCode::OK);
    server.stop().await;

    let mut cfg = config(data.path());
    cfg.token = Some("w".into());
    cfg.public_read = true;
    let server = Server::start(cfg).await;
    let r = server.get("/v1/jobs").await;
    assert_eq!(r.status(), StatusCode::OK);
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .body(SMALL_CASE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    server.stop().await;
}

#[tokio::test]
async fn an_empty_token_is_refused_at_start_up() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.token = Some(String::new());
    let e = sph_server::state(&cfg).unwrap_err().to_string();
    assert!(e.contains("--token") && e.contains("empty"), "{e}");
}

#[tokio::test]
async fn every_error_is_problem_json_and_points_at_its_field() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    server.wait_finished(&job.id).await;
    let send = |method: reqwest::Method, path: String| {
        server.http.request(method, server.url(&path)).send()
    };

    // A path that does not decode to UTF-8.
    let r = send(reqwest::Method::GET, "/v1/jobs/%FF".into())
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    problem_of(&r);
    // A request target beyond the limit.
    let long = format!("/v1/jobs/{}", "A".repeat(sph_server::MAX_URI_BYTES));
    let r = send(reqwest::Method::GET, long).await.unwrap();
    assert_eq!(r.status(), StatusCode::URI_TOO_LONG);
    problem_of(&r);
    // A method a resource does not take, OPTIONS included: 405 with its Allow.
    for method in [reqwest::Method::OPTIONS, reqwest::Method::PUT] {
        let r = send(method.clone(), "/v1/jobs".into()).await.unwrap();
        assert_eq!(r.status(), StatusCode::METHOD_NOT_ALLOWED, "{method}");
        assert!(r.headers().contains_key("allow"));
        problem_of(&r);
        let problem: Value = r.json().await.unwrap();
        assert_eq!(problem["status"], 405);
        assert!(problem["detail"].as_str().is_some_and(|d| !d.is_empty()));
    }
    // A range beyond the recording.
    let r = server
        .http
        .get(server.url(&format!("/v1/jobs/{}/recording", job.id)))
        .header("range", "bytes=999999999-")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::RANGE_NOT_SATISFIABLE);
    assert!(r.headers().contains_key("content-range"));
    problem_of(&r);

    // A missing field is pointed at itself, and the detail has no empty pointer.
    let mut case: Value = serde_json::from_str(SMALL_CASE).unwrap();
    case.as_object_mut().unwrap().remove("time");
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .body(case.to_string())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let problem: Value = r.json().await.unwrap();
    assert_eq!(problem["errors"][0]["pointer"], "/time", "{problem}");
    let detail = problem["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("malformed case JSON: /time: missing field `time`"),
        "{detail}"
    );
    server.stop().await;
}

#[tokio::test]
async fn deleting_a_job_whose_files_are_already_gone_succeeds() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let job = server.submit(SMALL_CASE).await;
    server.wait_finished(&job.id).await;
    std::fs::remove_dir_all(data.path().join("jobs").join(&job.id)).unwrap();
    let url = server.url(&format!("/v1/jobs/{}", job.id));
    let r = server.http.delete(&url).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    let r = server.http.get(&url).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    server.stop().await;
}

#[tokio::test]
async fn too_little_free_space_refuses_jobs_with_507() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.min_free_bytes = u64::MAX;
    let server = Server::start(cfg).await;
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .body(SMALL_CASE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::INSUFFICIENT_STORAGE);
    problem_of(&r);
    let problem: Value = r.json().await.unwrap();
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("--min-free-bytes"),
        "{problem}"
    );
    let left = std::fs::read_dir(data.path().join("jobs")).unwrap().count();
    assert_eq!(left, 0, "nothing is stored for a refused job");
    server.stop().await;
}

#[tokio::test]
async fn the_list_is_newest_first_and_paginated() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    let mut ids = Vec::new();
    for _ in 0..3 {
        let job = server.submit(SMALL_CASE).await;
        server.wait_finished(&job.id).await;
        ids.push(job.id);
    }
    let server = &server;
    let get = |query: String| async move {
        let r = server.get(&format!("/v1/jobs{query}")).await;
        assert_eq!(r.status(), StatusCode::OK);
        r.json::<JobList>().await.unwrap()
    };
    let first = get("?limit=2".into()).await;
    let page: Vec<&str> = first.jobs.iter().map(|j| j.id.as_str()).collect();
    assert_eq!(page, [&ids[2], &ids[1]]);
    let cursor = first.next_cursor.expect("a second page");
    let second = get(format!("?limit=2&cursor={cursor}")).await;
    assert_eq!(second.jobs.len(), 1);
    assert_eq!(second.jobs[0].id, ids[0]);
    assert!(second.next_cursor.is_none());
    let all = get(String::new()).await;
    assert_eq!(all.jobs.len(), 3);
}
