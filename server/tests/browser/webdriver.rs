//! A small W3C WebDriver client over reqwest, and the chromedriver process it talks to: the
//! dozen commands the dashboard's tests use (open a page, find elements, click, type, read
//! text and attributes, run a script, take screenshots, read the console log).

use std::net::TcpListener;
use std::os::unix::process::CommandExt as _;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use base64::Engine as _;
use serde_json::{json, Value};

/// The key under which WebDriver names an element (W3C WebDriver §12).
const ELEMENT_KEY: &str = "element-6066-11e4-a52e-4f735466cecf";

/// How long chromedriver has to come up.
const DRIVER_START: Duration = Duration::from_secs(20);

/// Chromium and chromedriver, found on this machine.
#[derive(Debug, Clone)]
pub struct Tools {
    pub chromium: PathBuf,
    pub chromedriver: PathBuf,
}

impl Tools {
    /// `$SPH_CHROMIUM` / `$SPH_CHROMEDRIVER`, or `chromium` and `chromedriver` on the `PATH`;
    /// `None` when either is missing.
    pub fn find() -> Option<Tools> {
        Some(Tools {
            chromium: tool("SPH_CHROMIUM", &["chromium", "chromium-browser"])?,
            chromedriver: tool("SPH_CHROMEDRIVER", &["chromedriver"])?,
        })
    }
}

fn tool(variable: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(given) = std::env::var_os(variable) {
        return Some(PathBuf::from(given));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| names.iter().map(move |n| dir.join(n)))
        .find(|p| p.is_file())
}

/// A chromedriver listening on a free local port. Dropped (a test's panic included), it is
/// killed with every browser it started: they share its process group.
#[derive(Debug)]
pub struct Driver {
    process: Child,
    url: String,
    http: reqwest::Client,
    chromium: PathBuf,
}

impl Driver {
    pub async fn start(tools: &Tools) -> anyhow::Result<Driver> {
        let port = TcpListener::bind("127.0.0.1:0")?.local_addr()?.port();
        let process = Command::new(&tools.chromedriver)
            .arg(format!("--port={port}"))
            .process_group(0)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .with_context(|| format!("starting {}", tools.chromedriver.display()))?;
        let driver = Driver {
            process,
            url: format!("http://127.0.0.1:{port}"),
            http: reqwest::Client::new(),
            chromium: tools.chromium.clone(),
        };
        let started = Instant::now();
        while started.elapsed() < DRIVER_START {
            if let Ok(r) = driver
                .http
                .get(format!("{}/status", driver.url))
                .send()
                .await
            {
                let status: Value = r.json().await.unwrap_or_default();
                if status["value"]["ready"] == true {
                    return Ok(driver);
                }
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        bail!("chromedriver did not answer on port {port} within {DRIVER_START:?}")
    }

    /// A new headless browser of `width`×`height` CSS pixels, its console log kept.
    pub async fn session(&self, width: u32, height: u32) -> anyhow::Result<Session> {
        let capabilities = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {
                "binary": self.chromium,
                "args": [
                    "--headless=new",
                    // Root (CI) cannot use Chromium's sandbox; the pages are our own.
                    "--no-sandbox",
                    "--disable-dev-shm-usage",
                    // WebGL on a machine without a GPU: SwiftShader, which Chromium now
                    // uses only when asked.
                    "--use-angle=swiftshader",
                    "--enable-unsafe-swiftshader",
                    "--enable-precise-memory-info",
                    "--force-device-scale-factor=1",
                    "--hide-scrollbars",
                    format!("--window-size={width},{height}"),
                ],
            },
        }}});
        let r = self
            .http
            .post(format!("{}/session", self.url))
            .json(&capabilities)
            .send()
            .await?;
        let value = answer(r).await.context("creating a browser session")?;
        let id = value["sessionId"]
            .as_str()
            .context("no sessionId in the new session's answer")?;
        let session = Session {
            http: self.http.clone(),
            base: format!("{}/session/{id}", self.url),
        };
        session.set_viewport(width, height).await?;
        Ok(session)
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        // Chromium outlives a killed chromedriver: kill the group, browsers and all.
        let group = format!("-{}", self.process.id());
        let _ = Command::new("kill")
            .args(["-KILL", "--", &group])
            .stderr(Stdio::null())
            .status();
        let _ = self.process.kill();
        let _ = self.process.wait();
    }
}

/// Whether `e` says that an element was replaced since it was found (the page re-renders):
/// the caller looks again.
pub fn is_stale(e: &anyhow::Error) -> bool {
    format!("{e:#}").contains("stale element reference")
}

/// The `value` of a WebDriver answer, or its error as text.
async fn answer(r: reqwest::Response) -> anyhow::Result<Value> {
    let status = r.status();
    let body: Value = r
        .json()
        .await
        .context("a WebDriver answer that is not JSON")?;
    let value = body.get("value").cloned().unwrap_or(Value::Null);
    if !status.is_success() {
        bail!(
            "WebDriver {status}: {} {}",
            value["error"].as_str().unwrap_or("?"),
            value["message"].as_str().unwrap_or("")
        );
    }
    Ok(value)
}

/// One browser.
#[derive(Debug, Clone)]
pub struct Session {
    http: reqwest::Client,
    base: String,
}

/// An element of a session's page.
#[derive(Debug, Clone)]
pub struct Element {
    session: Session,
    id: String,
}

/// One line of the browser's console log.
#[derive(Debug, Clone)]
pub struct LogEntry {
    pub level: String,
    pub message: String,
}

impl Session {
    async fn command(
        &self,
        method: reqwest::Method,
        path: &str,
        body: Value,
    ) -> anyhow::Result<Value> {
        let url = format!("{}{path}", self.base);
        let request = self.http.request(method.clone(), &url);
        // Only POST commands take a body (chromedriver refuses a DELETE with one).
        let request = if method == reqwest::Method::POST {
            request.json(&body)
        } else {
            request
        };
        answer(request.send().await?)
            .await
            .with_context(|| format!("{method} {path}"))
    }

    async fn post(&self, path: &str, body: Value) -> anyhow::Result<Value> {
        self.command(reqwest::Method::POST, path, body).await
    }

    async fn get(&self, path: &str) -> anyhow::Result<Value> {
        self.command(reqwest::Method::GET, path, Value::Null).await
    }

    /// Resizes the window so that the page itself is `width`×`height`: `--window-size`
    /// counts the (invisible) browser frame too.
    async fn set_viewport(&self, width: u32, height: u32) -> anyhow::Result<()> {
        let inner = self
            .execute("return [window.innerWidth, window.innerHeight];", vec![])
            .await?;
        let rect = self.get("/window/rect").await?;
        let grow = |outer: &Value, inner: &Value, want: u32| {
            outer.as_i64().unwrap_or(0) - inner.as_i64().unwrap_or(0) + i64::from(want)
        };
        self.post(
            "/window/rect",
            json!({
                "width": grow(&rect["width"], &inner[0], width),
                "height": grow(&rect["height"], &inner[1], height),
            }),
        )
        .await
        .map(drop)
    }

    pub async fn goto(&self, url: &str) -> anyhow::Result<()> {
        self.post("/url", json!({"url": url})).await.map(drop)
    }

    pub async fn current_url(&self) -> anyhow::Result<String> {
        let v = self.get("/url").await?;
        Ok(v.as_str().unwrap_or_default().to_string())
    }

    /// The elements matching a CSS selector, none if none does.
    pub async fn find_all(&self, css: &str) -> anyhow::Result<Vec<Element>> {
        let v = self
            .post("/elements", json!({"using": "css selector", "value": css}))
            .await?;
        let ids = v.as_array().cloned().unwrap_or_default();
        ids.iter()
            .map(|e| {
                let id = e[ELEMENT_KEY]
                    .as_str()
                    .context("an element without its id")?;
                Ok(Element {
                    session: self.clone(),
                    id: id.to_string(),
                })
            })
            .collect()
    }

    /// The first element matching `css`, waiting up to `timeout` for one to appear.
    pub async fn wait_for(&self, css: &str, timeout: Duration) -> anyhow::Result<Element> {
        let started = Instant::now();
        loop {
            if let Some(e) = self.find_all(css).await?.into_iter().next() {
                return Ok(e);
            }
            if started.elapsed() > timeout {
                bail!(
                    "no element {css} after {timeout:?} at {}",
                    self.current_url().await?
                );
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Runs `script` (a function body; `arguments` holds `args`) and returns what it returns.
    pub async fn execute(&self, script: &str, args: Vec<Value>) -> anyhow::Result<Value> {
        self.post("/execute/sync", json!({"script": script, "args": args}))
            .await
    }

    /// Runs `script` asynchronously: it calls `arguments[arguments.length - 1]` with its result
    /// (within chromedriver's script timeout, 30 s).
    pub async fn execute_async(&self, script: &str, args: Vec<Value>) -> anyhow::Result<Value> {
        self.post("/execute/async", json!({"script": script, "args": args}))
            .await
    }

    /// The visible page as PNG.
    pub async fn screenshot(&self) -> anyhow::Result<Vec<u8>> {
        png_of(self.get("/screenshot").await?)
    }

    /// The console's entries since the last call (Chromium's `goog:loggingPrefs` log).
    pub async fn browser_log(&self) -> anyhow::Result<Vec<LogEntry>> {
        let v = self.post("/se/log", json!({"type": "browser"})).await?;
        Ok(v.as_array()
            .cloned()
            .unwrap_or_default()
            .iter()
            .map(|e| LogEntry {
                level: e["level"].as_str().unwrap_or_default().to_string(),
                message: e["message"].as_str().unwrap_or_default().to_string(),
            })
            .collect())
    }

    /// Closes the browser.
    pub async fn quit(self) -> anyhow::Result<()> {
        self.command(reqwest::Method::DELETE, "", Value::Null)
            .await
            .map(drop)
    }
}

impl Element {
    fn path(&self, what: &str) -> String {
        format!("/element/{}/{what}", self.id)
    }

    /// The value to pass this element to a script as.
    pub fn as_argument(&self) -> Value {
        json!({ ELEMENT_KEY: self.id })
    }

    pub async fn click(&self) -> anyhow::Result<()> {
        self.session
            .post(&self.path("click"), json!({}))
            .await
            .map(drop)
    }

    pub async fn clear(&self) -> anyhow::Result<()> {
        self.session
            .post(&self.path("clear"), json!({}))
            .await
            .map(drop)
    }

    /// Types `text` into the element.
    pub async fn send_keys(&self, text: &str) -> anyhow::Result<()> {
        self.session
            .post(&self.path("value"), json!({"text": text}))
            .await
            .map(drop)
    }

    pub async fn text(&self) -> anyhow::Result<String> {
        let v = self.session.get(&self.path("text")).await?;
        Ok(v.as_str().unwrap_or_default().to_string())
    }

    /// The attribute `name`, `None` when absent.
    pub async fn attribute(&self, name: &str) -> anyhow::Result<Option<String>> {
        let v = self
            .session
            .get(&self.path(&format!("attribute/{name}")))
            .await?;
        Ok(v.as_str().map(str::to_string))
    }

    /// The DOM property `name` (a form field's current `value`, say), `null` when absent.
    pub async fn property(&self, name: &str) -> anyhow::Result<Value> {
        self.session
            .get(&self.path(&format!("property/{name}")))
            .await
    }

    /// The element as PNG, as it is drawn now.
    pub async fn screenshot(&self) -> anyhow::Result<Vec<u8>> {
        png_of(self.session.get(&self.path("screenshot")).await?)
    }
}

fn png_of(value: Value) -> anyhow::Result<Vec<u8>> {
    let text = value
        .as_str()
        .context("a screenshot that is not base64 text")?;
    Ok(base64::engine::general_purpose::STANDARD.decode(text)?)
}
