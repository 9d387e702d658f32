//! Following a job's WebSocket stream (live or replayed) and showing it: a progress bar with a
//! live line of energy and momentum drift, or NDJSON.

use indicatif::{ProgressBar, ProgressStyle};
use sph_proto::{DiagnosticsRecord, JobStatus, StatusRecord, StreamMessage};

/// Reads stream messages from `url` until the server closes; `on` sees each in order.
pub fn read_stream(
    url: &str,
    token: Option<&str>,
    mut on: impl FnMut(StreamMessage),
) -> Result<(), String> {
    use tungstenite::client::IntoClientRequest;
    let mut req = url
        .into_client_request()
        .map_err(|e| format!("{url}: {e}"))?;
    if let Some(t) = token {
        let v = format!("Bearer {t}")
            .parse()
            .map_err(|_| "invalid token".to_string())?;
        req.headers_mut().insert("authorization", v);
    }
    let (mut ws, _) = tungstenite::connect(req).map_err(|e| match e {
        tungstenite::Error::Http(resp) => {
            let body = resp
                .body()
                .as_deref()
                .map(String::from_utf8_lossy)
                .unwrap_or_default()
                .into_owned();
            crate::api::problem_line(resp.status().as_u16(), &body)
        }
        e => format!("cannot open {url}: {e}"),
    })?;
    loop {
        match ws.read() {
            Ok(tungstenite::Message::Text(t)) => {
                let msg: StreamMessage = serde_json::from_str(t.as_str())
                    .map_err(|e| format!("bad stream message: {e}"))?;
                on(msg);
            }
            Ok(tungstenite::Message::Close(_)) => return Ok(()),
            Ok(_) => {}
            Err(tungstenite::Error::ConnectionClosed) | Err(tungstenite::Error::AlreadyClosed) => {
                return Ok(())
            }
            Err(e) => return Err(format!("stream interrupted: {e}")),
        }
    }
}

/// Shows a stream to a person (progress bar) or a program (`json`: one message per line).
#[derive(Debug)]
pub struct Display {
    json: bool,
    bar: Option<ProgressBar>,
    t_end: f64,
    first: Option<DiagnosticsRecord>,
    /// The last status seen (the terminal one at the end of a stream).
    pub last_status: Option<StatusRecord>,
    pub last_diagnostics: Option<DiagnosticsRecord>,
    pub lagged: u64,
}

impl Display {
    pub fn new(json: bool, t_end: f64) -> Self {
        let bar = (!json).then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {bar:30} {percent:>3}% ETA {eta} {msg}",
                )
                .expect("valid template"),
            );
            bar
        });
        Display {
            json,
            bar,
            t_end,
            first: None,
            last_status: None,
            last_diagnostics: None,
            lagged: 0,
        }
    }

    pub fn show(&mut self, msg: StreamMessage) {
        if self.json {
            if let Ok(line) = serde_json::to_string(&msg) {
                println!("{line}");
            }
        }
        match msg {
            StreamMessage::Diagnostics(d) => {
                let first = *self.first.get_or_insert(d);
                if let Some(bar) = &self.bar {
                    bar.set_position((d.t / self.t_end.max(f64::MIN_POSITIVE) * 1000.0) as u64);
                    let drift = d.energy_drift_since(&first);
                    let dp = d.momentum_change_since(&first);
                    bar.set_message(format!(
                        "step {} t {:.4} ΔE/E {drift:+.2e} |ΔP| {dp:.2e}",
                        d.step, d.t
                    ));
                }
                self.last_diagnostics = Some(d);
            }
            StreamMessage::Status(s) => self.last_status = Some(s),
            StreamMessage::Lagged { skipped } => self.lagged += skipped,
        }
    }

    /// Clears the bar and prints the outcome; true when the job succeeded.
    pub fn finish(&self) -> bool {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        let ok = self
            .last_status
            .as_ref()
            .is_some_and(|s| s.status == JobStatus::Succeeded);
        if !self.json {
            match &self.last_status {
                Some(s) => {
                    let why = s
                        .error
                        .as_deref()
                        .map(|e| format!(": {e}"))
                        .unwrap_or_default();
                    println!("{} at step {}, t = {}{why}", s.status.as_str(), s.step, s.t);
                }
                None => println!("the stream ended without a status"),
            }
            if self.lagged > 0 {
                println!("(this terminal fell behind and skipped {} live messages; the recording has them all)", self.lagged);
            }
        }
        ok
    }
}
