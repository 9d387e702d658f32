//! A hostile sweep against a real `sphd`: malformed submissions, hostile paths, methods,
//! queries and headers, each sent as raw bytes over TCP so that nothing is normalised on the
//! way. Every one must be answered 4xx with an RFC 9457 `application/problem+json` body whose
//! `status` is the HTTP status; a refused case also names where (`errors[].pointer`). After the
//! sweep the server still serves and holds no job that should have been refused.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

use sph_e2e::{preset, Server};

/// One answer: status, headers (names lower-cased) and body.
struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Sends `request` as is (it must ask for `Connection: close`) and reads the whole answer.
fn send(server: &Server, request: &[u8]) -> Answer {
    let addr = server.url.trim_start_matches("http://");
    let mut stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    // A server may answer (414, 413, 431) and close before the whole request is sent: the
    // write then fails, and the answer is what counts.
    let _ = stream.write_all(request);
    let mut raw = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        match stream.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => raw.extend_from_slice(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            // A reset after the answer (the rest of our request unread) ends it too.
            Err(e) if !raw.is_empty() => {
                println!("read ended by {e} after {} bytes", raw.len());
                break;
            }
            Err(e) => panic!("no answer: {e}"),
        }
    }
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .unwrap_or_else(|| panic!("no header end in {:?}", String::from_utf8_lossy(&raw)));
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.split("\r\n");
    let status: u16 = lines
        .next()
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no status line in {head:?}"));
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut body = raw[split + 4..].to_vec();
    if headers
        .iter()
        .any(|(n, v)| n == "transfer-encoding" && v.contains("chunked"))
    {
        body = dechunk(&body);
    }
    Answer {
        status,
        headers,
        body,
    }
}

/// The payload of a chunked body.
fn dechunk(mut body: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let Some(eol) = body.windows(2).position(|w| w == b"\r\n") else {
            return out;
        };
        let size = usize::from_str_radix(
            String::from_utf8_lossy(&body[..eol])
                .split(';')
                .next()
                .unwrap()
                .trim(),
            16,
        )
        .unwrap_or(0);
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&body[eol + 2..eol + 2 + size]);
        body = &body[eol + 2 + size + 2..];
    }
}

fn get(path: &str) -> Vec<u8> {
    get_with(path, "")
}

fn get_with(path: &str, extra: &str) -> Vec<u8> {
    format!("GET {path} HTTP/1.1\r\nHost: sweep\r\nConnection: close\r\n{extra}\r\n").into_bytes()
}

fn request(method: &str, path: &str, extra: &str, body: &[u8]) -> Vec<u8> {
    let mut r = format!(
        "{method} {path} HTTP/1.1\r\nHost: sweep\r\nConnection: close\r\n{extra}Content-Length: {}\r\n\r\n",
        body.len()
    )
    .into_bytes();
    r.extend_from_slice(body);
    r
}

fn submit(body: &[u8]) -> Vec<u8> {
    request(
        "POST",
        "/v1/jobs",
        "Content-Type: application/json\r\n",
        body,
    )
}

/// The answer is a 4xx problem: its media type, its `status`, its title and, for refused cases,
/// pointers to where.
fn assert_problem(name: &str, a: &Answer) {
    assert!(
        (400..500).contains(&a.status),
        "{name}: status {} ({})",
        a.status,
        String::from_utf8_lossy(&a.body)
    );
    let media = a.header("content-type").unwrap_or("");
    assert!(
        media.starts_with("application/problem+json"),
        "{name}: {} answered as {media:?}: {:?}",
        a.status,
        String::from_utf8_lossy(&a.body)
    );
    let problem: serde_json::Value = serde_json::from_slice(&a.body)
        .unwrap_or_else(|e| panic!("{name}: body is not JSON ({e}): {:?}", a.body));
    assert_eq!(problem["status"], a.status, "{name}: {problem}");
    assert!(
        problem["title"].as_str().is_some_and(|t| !t.is_empty()),
        "{name}: {problem}"
    );
    if matches!(a.status, 400 | 422) && problem.get("errors").is_some() {
        let errors = problem["errors"].as_array().unwrap();
        assert!(!errors.is_empty(), "{name}: {problem}");
        for e in errors {
            let pointer = e["pointer"].as_str().unwrap();
            assert!(
                pointer.is_empty() || pointer.starts_with('/'),
                "{name}: {e}"
            );
            assert!(
                e["detail"].as_str().is_some_and(|d| !d.is_empty()),
                "{name}: {e}"
            );
        }
    }
}

/// `sod_1d` with `pointer` set to `value`.
fn sod_with(pointer: &str, value: serde_json::Value) -> Vec<u8> {
    let mut case: serde_json::Value = serde_json::from_str(&preset("sod_1d")).unwrap();
    *case.pointer_mut(pointer).unwrap() = value;
    case.to_string().into_bytes()
}

/// `sod_1d` ending at t = 1e400, which no f64 holds.
fn beyond_f64() -> Vec<u8> {
    let case = String::from_utf8(sod_with("/time/end", serde_json::json!(12345.0))).unwrap();
    assert!(case.contains("12345.0"));
    case.replace("12345.0", "1e400").into_bytes()
}

fn refused_cases() -> Vec<(&'static str, Vec<u8>, u16)> {
    use serde_json::json;
    let mut deep = "[".repeat(10_000);
    deep.push_str(&"]".repeat(10_000));
    vec![
        ("empty body", b"".to_vec(), 400),
        ("not JSON", b"{".to_vec(), 400),
        ("an array", b"[]".to_vec(), 400),
        ("null", b"null".to_vec(), 400),
        (
            "trailing garbage",
            [preset("sod_1d").as_bytes(), b" x"].concat(),
            400,
        ),
        ("not UTF-8", b"{\"name\": \"\xff\xfe\"}".to_vec(), 400),
        ("nested 10,000 deep", deep.into_bytes(), 400),
        ("a number beyond f64", beyond_f64(), 400),
        (
            "an unknown key",
            sod_with("/time", json!({"end": 0.2, "ende": 1})),
            400,
        ),
        ("a missing key", sod_with("/time", json!({})), 400),
        (
            "a string for a number",
            sod_with("/time/end", json!("0.2")),
            400,
        ),
        ("dimension 4", sod_with("/dimension", json!(4)), 422),
        (
            "negative spacing",
            sod_with("/particles/0/spacing", json!(-0.01)),
            422,
        ),
        (
            "zero spacing",
            sod_with("/particles/0/spacing", json!(0.0)),
            422,
        ),
        (
            "a denormal density",
            sod_with("/particles/0/density", json!(5e-324)),
            422,
        ),
        (
            "a vanishing spacing",
            sod_with("/particles/0/spacing", json!(1e-300)),
            422,
        ),
        (
            "frame interval 1e-300",
            sod_with("/output/frame_interval", json!(1e-300)),
            422,
        ),
        (
            "frame interval 1e-12",
            sod_with("/output/frame_interval", json!(1e-12)),
            422,
        ),
        (
            "a negative end time",
            sod_with("/time/end", json!(-1.0)),
            422,
        ),
        (
            "too many boundaries",
            sod_with("/domain/boundaries", json!(["wall", "wall"])),
            422,
        ),
        (
            "a block outside the domain",
            sod_with("/particles/0/box/min", json!([-5.0])),
            422,
        ),
        (
            "a 1,000-character name",
            sod_with("/name", json!("x".repeat(1000))),
            422,
        ),
        (
            "a name with a path",
            sod_with("/name", json!("../../etc/passwd")),
            422,
        ),
        (
            "gamma 1",
            sod_with("/physics/eos/ideal_gas/gamma", json!(1.0)),
            422,
        ),
        ("too large a body", vec![b' '; 2 << 20], 413),
    ]
}

#[test]
fn a_hostile_sweep_is_answered_with_4xx_problems() {
    let server = Server::start();
    let mut checked = 0;
    for (name, body, status) in refused_cases() {
        let a = send(&server, &submit(&body));
        assert_eq!(
            a.status,
            status,
            "{name}: {}",
            String::from_utf8_lossy(&a.body)
        );
        assert_problem(name, &a);
        checked += 1;
    }
    // Something finished, for the Range and DELETE requests below.
    let done = server.submit(&sph_e2e::sod_respaced(2.0));
    let done = server.wait(&done.id);
    let id = done.id.as_str();
    let unknown = "01ARZ3NDEKTSV4RRFFQ69G5FAV";
    let long_path = format!("/v1/jobs/{}", "a".repeat(20_000));
    let requests: Vec<(&str, Vec<u8>)> = vec![
        ("an unknown job", get(&format!("/v1/jobs/{unknown}"))),
        ("a job id that is not one", get("/v1/jobs/not-an-id")),
        (
            "traversal in the id",
            get("/v1/jobs/..%2F..%2Fetc%2Fpasswd"),
        ),
        ("a raw traversal", get("/v1/jobs/../../etc/passwd")),
        ("%FF in the path", get("/v1/jobs/%FF")),
        (
            "a raw traversal of the dashboard",
            get("/assets/../../Cargo.toml"),
        ),
        (
            "an encoded traversal of the dashboard",
            get("/assets/..%2F..%2FCargo.toml"),
        ),
        ("%FF in a dashboard file", get("/assets/%FF")),
        (
            "PUT on a dashboard file",
            request("PUT", "/assets/style.css", "", b"x"),
        ),
        ("an unknown resource", get("/v2/anything")),
        ("a 20,000-byte path", get(&long_path)),
        ("OPTIONS", request("OPTIONS", "/v1/jobs", "", b"")),
        ("PUT on jobs", request("PUT", "/v1/jobs", "", b"{}")),
        (
            "PATCH on a job",
            request("PATCH", &format!("/v1/jobs/{id}"), "", b"{}"),
        ),
        ("a bad limit", get("/v1/jobs?limit=abc")),
        ("a zero limit", get("/v1/jobs?limit=0")),
        ("an unknown query key", get("/v1/jobs?limits=3")),
        (
            "a stream without an upgrade",
            get(&format!("/v1/jobs/{id}/stream")),
        ),
        ("every=0", get(&format!("/v1/jobs/{id}/stream?every=0"))),
        (
            "a negative from_step",
            get(&format!("/v1/jobs/{id}/stream?from_step=-1")),
        ),
        (
            "a from_step beyond u64",
            get(&format!(
                "/v1/jobs/{id}/stream?from_step=184467440737095516160"
            )),
        ),
        (
            "a negative replay speed",
            get(&format!("/v1/jobs/{id}/replay?speed=-1")),
        ),
        (
            "a Range beyond the file",
            request(
                "GET",
                &format!("/v1/jobs/{id}/recording"),
                "Range: bytes=999999999-\r\n",
                b"",
            ),
        ),
        (
            "cancel of a finished job",
            request("POST", &format!("/v1/jobs/{id}/cancel"), "", b""),
        ),
        (
            "cancel of an unknown job",
            request("POST", &format!("/v1/jobs/{unknown}/cancel"), "", b""),
        ),
        (
            "delete of an unknown job",
            request("DELETE", &format!("/v1/jobs/{unknown}"), "", b""),
        ),
        (
            "continue of an unknown job",
            request(
                "POST",
                &format!("/v1/jobs/{unknown}/continue"),
                "",
                b"{\"end\": 1}",
            ),
        ),
        (
            "continue with a body that is not an end",
            request(
                "POST",
                &format!("/v1/jobs/{id}/continue"),
                "",
                b"[1e999, {\"x\":",
            ),
        ),
        (
            "continue to a NaN-like end",
            request(
                "POST",
                &format!("/v1/jobs/{id}/continue"),
                "",
                b"{\"end\": -1e308}",
            ),
        ),
        (
            "a cross-site page's text/plain submission",
            request(
                "POST",
                "/v1/jobs",
                "Content-Type: text/plain\r\nOrigin: http://evil.example\r\n",
                preset("sod_1d").as_bytes(),
            ),
        ),
        (
            "a cross-site page's cancel",
            request(
                "POST",
                &format!("/v1/jobs/{id}/cancel"),
                "Origin: http://evil.example\r\n",
                b"",
            ),
        ),
        (
            "a cross-site page's WebSocket",
            get_with(
                &format!("/v1/jobs/{id}/stream"),
                "Origin: http://evil.example\r\nUpgrade: websocket\r\n\
                 Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n",
            ),
        ),
    ];
    for (name, raw) in &requests {
        let a = send(&server, raw);
        assert_problem(name, &a);
        checked += 1;
    }
    // Still serving, and only the one job that was meant to run exists.
    let health = send(&server, &get("/v1/health"));
    assert_eq!(health.status, 200);
    let list: serde_json::Value =
        serde_json::from_slice(&send(&server, &get("/v1/jobs")).body).unwrap();
    assert_eq!(list["jobs"].as_array().unwrap().len(), 1, "{list}");
    println!("{checked} hostile requests answered with 4xx problem+json");
}
