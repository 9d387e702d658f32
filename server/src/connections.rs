//! Accepting connections: at most `--max-connections` at once (a WebSocket counts until it
//! closes; beyond the limit a connection is answered 503 problem+json and closed), request
//! headers within `--header-timeout-seconds` (408 problem+json for the first request of a
//! connection, whose head is read here; hyper closes a connection whose later request is late,
//! without an answer), and a graceful stop that lets the requests in flight finish.

use std::future::Future;
use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use axum::http::StatusCode;
use axum::Router;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{watch, OwnedSemaphorePermit, Semaphore};

use crate::error::{problem_body, PROBLEM_JSON};

/// How long a refused connection is given to take its 503.
const REFUSAL_TIMEOUT: Duration = Duration::from_secs(1);

/// What a connection may use.
#[derive(Debug, Clone, Copy)]
pub struct ConnectionLimits {
    pub max_connections: u32,
    pub header_timeout: Duration,
}

/// The connections being served, to stop them and to wait for them.
#[derive(Debug)]
pub struct Connections {
    permits: Arc<Semaphore>,
    max: u32,
    stop: watch::Sender<bool>,
}

impl Connections {
    /// Asks every connection to finish its request in flight and close.
    pub fn stop(&self) {
        let _ = self.stop.send(true);
    }

    /// Waits until every connection has closed, at most `timeout`; whether they all did.
    pub async fn drained(&self, timeout: Duration) -> bool {
        tokio::time::timeout(timeout, self.permits.acquire_many(self.max))
            .await
            .is_ok()
    }
}

/// Serves `app` on `listener` until `shutdown` resolves, then stops accepting and returns the
/// open connections (still being served) for the caller to stop and drain.
pub async fn serve(
    listener: TcpListener,
    app: Router,
    limits: ConnectionLimits,
    shutdown: impl Future<Output = ()>,
) -> Connections {
    let permits = Arc::new(Semaphore::new(limits.max_connections as usize));
    let (stop, stopped) = watch::channel(false);
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let stream = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok((stream, _)) => {
                    // Stream messages are small: send each at once.
                    let _ = stream.set_nodelay(true);
                    stream
                }
                Err(e) => {
                    // Out of file descriptors, say: wait a little instead of spinning.
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut shutdown => break,
        };
        match Arc::clone(&permits).try_acquire_owned() {
            Ok(permit) => {
                let io = Counted {
                    stream,
                    _permit: permit,
                };
                tokio::spawn(connection(io, app.clone(), limits, stopped.clone()));
            }
            Err(_) => {
                tracing::warn!(
                    max = limits.max_connections,
                    "connection refused: too many connections"
                );
                tokio::spawn(refuse(stream, limits.max_connections));
            }
        }
    }
    Connections {
        permits,
        max: limits.max_connections,
        stop,
    }
}

/// Serves one connection (HTTP/1.1, upgrades to WebSocket allowed) until it closes or the
/// server stops (then after its request in flight).
async fn connection(
    mut io: Counted,
    app: Router,
    limits: ConnectionLimits,
    mut stop: watch::Receiver<bool>,
) {
    let head = match first_head(&mut io, limits.header_timeout).await {
        Ok(head) => head,
        Err(Some((status, detail))) => {
            answer_and_close(&mut io.stream, status, &detail).await;
            return;
        }
        Err(None) => return,
    };
    let io = Prefixed {
        prefix: head,
        at: 0,
        inner: io,
    };
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout);
    let conn = builder
        .serve_connection(TokioIo::new(io), TowerToHyperService::new(app))
        .with_upgrades();
    let mut conn = std::pin::pin!(conn);
    let served = tokio::select! {
        served = conn.as_mut() => served,
        () = async { let _ = stop.wait_for(|stop| *stop).await; } => {
            conn.as_mut().graceful_shutdown();
            conn.await
        }
    };
    if let Err(e) = served {
        tracing::debug!(error = %e, "connection ended with an error");
    }
}

/// Longest request head read before hyper takes over (431 beyond), and longest request line
/// (414 beyond: hyper's own limit, 64 KiB, would answer with an empty body).
const MAX_HEAD_BYTES: usize = 64 * 1024;
const MAX_REQUEST_LINE_BYTES: usize = crate::routes::MAX_URI_BYTES + 64;

/// The first request's head, read here rather than by hyper so that a late or oversized one
/// gets a problem+json answer (408, 414, 431); later requests on the connection are hyper's,
/// which closes a connection whose head is late without an answer. `Err(None)`: the client
/// went away, or sent nothing at all in time (there is nothing to answer).
async fn first_head(
    io: &mut Counted,
    timeout: Duration,
) -> Result<Vec<u8>, Option<(StatusCode, String)>> {
    let deadline = tokio::time::Instant::now() + timeout;
    let mut head = Vec::with_capacity(1024);
    let mut buf = [0u8; 4096];
    loop {
        if head.windows(4).any(|w| w == b"\r\n\r\n") {
            return Ok(head);
        }
        let line = head
            .windows(2)
            .position(|w| w == b"\r\n")
            .unwrap_or(head.len());
        if line > MAX_REQUEST_LINE_BYTES {
            return Err(Some((
                StatusCode::URI_TOO_LONG,
                format!("the request line is longer than {MAX_REQUEST_LINE_BYTES} bytes"),
            )));
        }
        if head.len() > MAX_HEAD_BYTES {
            return Err(Some((
                StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
                format!("the request head is longer than {MAX_HEAD_BYTES} bytes"),
            )));
        }
        match tokio::time::timeout_at(deadline, io.stream.read(&mut buf)).await {
            Ok(Ok(0)) | Ok(Err(_)) => return Err(None),
            Ok(Ok(n)) => head.extend_from_slice(&buf[..n]),
            Err(_) if head.is_empty() => return Err(None),
            Err(_) => {
                return Err(Some((
                    StatusCode::REQUEST_TIMEOUT,
                    format!(
                        "the request headers did not arrive within {} s",
                        timeout.as_secs()
                    ),
                )))
            }
        }
    }
}

/// Answers a connection beyond the limit with 503 and closes it.
async fn refuse(mut stream: TcpStream, max: u32) {
    answer_and_close(
        &mut stream,
        StatusCode::SERVICE_UNAVAILABLE,
        &format!("the server is serving its limit of {max} connections; try again shortly"),
    )
    .await;
}

/// Writes one problem+json answer outside hyper, then closes the connection.
async fn answer_and_close(stream: &mut TcpStream, status: StatusCode, detail: &str) {
    let body = problem_body(status, detail);
    let retry = if status == StatusCode::SERVICE_UNAVAILABLE {
        "retry-after: 1\r\n"
    } else {
        ""
    };
    let head = format!(
        "HTTP/1.1 {} {}\r\ncontent-type: {PROBLEM_JSON}\r\n\
         content-length: {}\r\n{retry}connection: close\r\n\r\n",
        status.as_u16(),
        status.canonical_reason().unwrap_or("Error"),
        body.len()
    );
    let _ = tokio::time::timeout(REFUSAL_TIMEOUT, async {
        stream.write_all(head.as_bytes()).await?;
        stream.write_all(&body).await?;
        stream.shutdown().await?;
        // Read what the client sent, so that closing does not reset the connection before
        // it has read the answer.
        let mut sink = [0u8; 4096];
        while stream.read(&mut sink).await? > 0 {}
        io::Result::Ok(())
    })
    .await;
}

/// A connection holding its place under the limit until it is dropped, which for a WebSocket
/// is when the socket closes (the upgrade takes the connection along).
struct Counted {
    stream: TcpStream,
    _permit: OwnedSemaphorePermit,
}

impl AsyncRead for Counted {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_read(cx, buf)
    }
}

impl AsyncWrite for Counted {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.stream).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_shutdown(cx)
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.stream).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.stream.is_write_vectored()
    }
}

/// The connection with the bytes already read from it put back in front, for hyper.
struct Prefixed {
    prefix: Vec<u8>,
    at: usize,
    inner: Counted,
}

impl AsyncRead for Prefixed {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = &mut *self;
        if this.at < this.prefix.len() {
            let n = buf.remaining().min(this.prefix.len() - this.at);
            buf.put_slice(&this.prefix[this.at..this.at + n]);
            this.at += n;
            if this.at == this.prefix.len() {
                this.prefix = Vec::new();
                this.at = 0;
            }
            return Poll::Ready(Ok(()));
        }
        Pin::new(&mut this.inner).poll_read(cx, buf)
    }
}

impl AsyncWrite for Prefixed {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.inner).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.inner).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }
}
