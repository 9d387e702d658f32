//! Clients that hold connections: a body that never arrives (408), headers that never end
//! (closed), more connections than allowed (503). Raw TCP, since well-behaved clients cannot
//! misbehave on purpose.

mod common;

use std::time::{Duration, Instant};

use common::{config, Server};
use reqwest::StatusCode;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Longest wait for the server to react, far beyond the 1 s timeouts the tests configure, so
/// that a loaded machine does not fail them; without the timeouts they would wait forever.
const LIVENESS: Duration = Duration::from_secs(20);

/// Reads until the server closes the connection (or `LIVENESS` passes: `None`).
async fn read_to_close(stream: &mut TcpStream) -> Option<String> {
    let mut answer = Vec::new();
    let read = tokio::time::timeout(LIVENESS, stream.read_to_end(&mut answer)).await;
    match read {
        Ok(Ok(_)) => Some(String::from_utf8_lossy(&answer).into_owned()),
        // A reset after the answer is a close too.
        Ok(Err(_)) => Some(String::from_utf8_lossy(&answer).into_owned()),
        Err(_) => None,
    }
}

#[tokio::test]
async fn a_body_that_does_not_arrive_gets_408_problem_json() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.body_timeout_seconds = 1;
    let server = Server::start(cfg).await;
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    stream
        .write_all(b"POST /v1/jobs HTTP/1.1\r\nhost: x\r\ncontent-length: 2000\r\n\r\n{\"name\":")
        .await
        .unwrap();
    let sent = Instant::now();
    let answer = read_to_close(&mut stream)
        .await
        .expect("the server answers and closes");
    let waited = sent.elapsed();
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(answer.contains("application/problem+json"), "{answer}");
    assert!(answer.contains("8 of 2000 bytes"), "{answer}");
    assert!(
        waited >= Duration::from_millis(900),
        "answered after {waited:?}"
    );
    server.stop().await;
}

#[tokio::test]
async fn headers_that_never_end_get_408_problem_json() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.header_timeout_seconds = 1;
    let server = Server::start(cfg).await;
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    stream
        .write_all(b"GET /v1/health HTTP/1.1\r\nhost: x\r\nx-slow: ")
        .await
        .unwrap();
    let answer = read_to_close(&mut stream)
        .await
        .expect("the server answers and closes");
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(answer.contains("application/problem+json"), "{answer}");
    // A later request of a kept-alive connection that stalls is closed (by hyper).
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    stream
        .write_all(b"GET /v1/health HTTP/1.1\r\nhost: x\r\n\r\nGET /v1/health HTTP/1.1\r\n")
        .await
        .unwrap();
    let answer = read_to_close(&mut stream)
        .await
        .expect("the server closes the connection");
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    // The server still serves others.
    let r = server.get("/v1/health").await;
    assert_eq!(r.status(), StatusCode::OK);
    server.stop().await;
}

#[tokio::test]
async fn an_overlong_request_line_or_head_gets_problem_json() {
    let data = tempfile::tempdir().unwrap();
    let server = Server::start(config(data.path())).await;
    // Beyond hyper's own 64 KiB limit too, where it would answer 414 with an empty body.
    for (request, status) in [
        (
            format!(
                "GET /v1/jobs/{} HTTP/1.1\r\nhost: x\r\n\r\n",
                "A".repeat(70_000)
            ),
            "HTTP/1.1 414",
        ),
        (
            format!(
                "GET /v1/health HTTP/1.1\r\nhost: x\r\nx-big: {}\r\n\r\n",
                "b".repeat(70_000)
            ),
            "HTTP/1.1 431",
        ),
    ] {
        let mut stream = TcpStream::connect(server.addr).await.unwrap();
        // The server may answer before it has read everything: a failed write is fine.
        let _ = stream.write_all(request.as_bytes()).await;
        let answer = read_to_close(&mut stream).await.expect("an answer");
        assert!(answer.starts_with(status), "{status}: {answer}");
        assert!(answer.contains("application/problem+json"), "{answer}");
    }
    server.stop().await;
}

/// The status line of the answer to a health check on a new connection, which stays open.
async fn health_on_new_connection(server: &Server) -> (TcpStream, String) {
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    stream
        .write_all(b"GET /v1/health HTTP/1.1\r\nhost: x\r\n\r\n")
        .await
        .unwrap();
    let mut answer = Vec::new();
    let mut buf = [0u8; 4096];
    let deadline = Instant::now() + LIVENESS;
    while !answer.windows(4).any(|w| w == b"\r\n\r\n") && Instant::now() < deadline {
        match tokio::time::timeout(LIVENESS, stream.read(&mut buf)).await {
            Ok(Ok(0)) | Ok(Err(_)) | Err(_) => break,
            Ok(Ok(n)) => answer.extend_from_slice(&buf[..n]),
        }
    }
    (stream, String::from_utf8_lossy(&answer).into_owned())
}

#[tokio::test]
async fn connections_beyond_the_limit_get_503_problem_json() {
    let data = tempfile::tempdir().unwrap();
    let mut cfg = config(data.path());
    cfg.max_connections = 2;
    let server = Server::start(cfg).await;
    // Hold connections open (keep-alive) until one is refused; the test client's own pooled
    // connection from start-up may hold one of the two places.
    let mut holders = Vec::new();
    let refusal = loop {
        let (stream, answer) = health_on_new_connection(&server).await;
        if answer.starts_with("HTTP/1.1 200") {
            holders.push(stream);
            assert!(holders.len() <= 2, "a third connection was served");
        } else {
            let mut stream = stream;
            break answer + &read_to_close(&mut stream).await.unwrap_or_default();
        }
    };
    assert!(!holders.is_empty());
    assert!(refusal.starts_with("HTTP/1.1 503"), "{refusal}");
    assert!(refusal.contains("application/problem+json"), "{refusal}");
    assert!(refusal.contains("limit of 2 connections"), "{refusal}");

    // Their places come back when they close.
    drop(holders);
    let mut served = false;
    for _ in 0..200 {
        let (_, answer) = health_on_new_connection(&server).await;
        if answer.starts_with("HTTP/1.1 200") {
            served = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(served, "no connection got through after the holders closed");
    server.stop().await;
}
