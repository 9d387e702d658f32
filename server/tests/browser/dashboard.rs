//! The dashboard as a test sees it: a browser session on a sphd's page, with the waits the
//! page's DOM contract (docs/dashboard.md) makes possible. Every wait is bounded in time.

use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use serde_json::Value;

use super::webdriver::{is_stale, Element, Session, Tools};

/// How often a wait looks again.
const POLL: Duration = Duration::from_millis(50);

/// Chromium and chromedriver, or `None` (after saying so) when they are missing; with
/// `SPH_REQUIRE_BROWSER=1` (CI) their absence is a failure.
pub fn tools_or_skip(test: &str) -> Option<Tools> {
    if let Some(tools) = Tools::find() {
        return Some(tools);
    }
    let why = "chromium or chromedriver not found (Debian: apt-get install chromium \
               chromium-driver; or set SPH_CHROMIUM and SPH_CHROMEDRIVER)";
    assert!(
        std::env::var("SPH_REQUIRE_BROWSER").as_deref() != Ok("1"),
        "{test}: {why}, and SPH_REQUIRE_BROWSER=1"
    );
    eprintln!("skipping {test}: {why}");
    None
}

/// One browser on one sphd.
#[derive(Debug, Clone)]
pub struct Dashboard {
    pub session: Session,
    /// `http://127.0.0.1:PORT`.
    pub origin: String,
}

impl Dashboard {
    /// Opens `#/…` `route` of the page, and waits until its script runs and has shown a
    /// page (`window.sphDashboard.ready`): a click before then would meet no handler.
    pub async fn open(&self, route: &str) -> anyhow::Result<()> {
        self.session
            .goto(&format!("{}/{route}", self.origin))
            .await?;
        self.wait_ready(&format!("opening {route}")).await
    }

    /// Waits until the page is shown (`window.sphDashboard.ready`) after `what`.
    async fn wait_ready(&self, what: &str) -> anyhow::Result<()> {
        let started = Instant::now();
        while self.state().await?["ready"] != true {
            if started.elapsed() > Duration::from_secs(10) {
                bail!("window.sphDashboard.ready is not true 10 s after {what}");
            }
            tokio::time::sleep(POLL).await;
        }
        Ok(())
    }

    /// Moves the page to `#/…` `route` as a link does (a hash change, no reload), and
    /// returns once the dashboard has begun showing it (its `hashchange` handler ran), not
    /// waiting for the new page to be ready.
    pub async fn set_route(&self, route: &str) -> anyhow::Result<()> {
        // A listener added now runs after the dashboard's, which clears `ready` at once.
        let script = "const done = arguments[arguments.length - 1]; \
                      if (location.hash === arguments[0]) return done(false); \
                      window.addEventListener('hashchange', () => done(true), {once: true}); \
                      location.hash = arguments[0];";
        let changed = self
            .session
            .execute_async(script, vec![route.into()])
            .await?;
        anyhow::ensure!(changed == true, "the page was on {route} already");
        Ok(())
    }

    /// Moves the page to `route` (a hash change) and waits until that page is ready.
    pub async fn navigate(&self, route: &str) -> anyhow::Result<()> {
        self.set_route(route).await?;
        self.wait_ready(&format!("navigating to {route}")).await
    }

    /// Types the token into `#token`, saves it and waits for the page shown again with it.
    pub async fn use_token(&self, token: &str) -> anyhow::Result<()> {
        let field = self.element("#token").await?;
        field.clear().await?;
        field.send_keys(token).await?;
        self.element("#token-save").await?.click().await?;
        self.wait_ready("saving the token").await
    }

    /// The first element matching `css`, waiting up to 10 s for it.
    pub async fn element(&self, css: &str) -> anyhow::Result<Element> {
        self.session.wait_for(css, Duration::from_secs(10)).await
    }

    /// Waits until the text of `css` satisfies `done`; returns it.
    pub async fn wait_text(
        &self,
        css: &str,
        timeout: Duration,
        done: impl Fn(&str) -> bool,
    ) -> anyhow::Result<String> {
        let started = Instant::now();
        let mut last = None;
        while started.elapsed() < timeout {
            if let Some(e) = self.session.find_all(css).await?.into_iter().next() {
                match e.text().await {
                    Ok(text) if done(&text) => return Ok(text),
                    Ok(text) => last = Some(text),
                    Err(e) if is_stale(&e) => {}
                    Err(e) => return Err(e),
                }
            }
            tokio::time::sleep(POLL).await;
        }
        bail!("{css}: text {last:?} after {timeout:?}")
    }

    /// The attribute `name` of `css` as a number, `None` while the element or the attribute
    /// is missing.
    pub async fn number(&self, css: &str, name: &str) -> anyhow::Result<Option<f64>> {
        let Some(e) = self.session.find_all(css).await?.into_iter().next() else {
            return Ok(None);
        };
        let Some(text) = e.attribute(name).await? else {
            return Ok(None);
        };
        let n = text
            .trim()
            .parse()
            .with_context(|| format!("{css}[{name}] = {text:?}, not a number"))?;
        Ok(Some(n))
    }

    /// Waits until the attribute `name` of `css` is a number satisfying `done`; returns it.
    pub async fn wait_number(
        &self,
        css: &str,
        name: &str,
        timeout: Duration,
        done: impl Fn(f64) -> bool,
    ) -> anyhow::Result<f64> {
        let started = Instant::now();
        let mut last = None;
        while started.elapsed() < timeout {
            last = match self.number(css, name).await {
                Err(e) if is_stale(&e) => None,
                other => other?,
            };
            if let Some(n) = last.filter(|&n| done(n)) {
                return Ok(n);
            }
            tokio::time::sleep(POLL).await;
        }
        bail!("{css}[{name}] = {last:?} after {timeout:?}")
    }

    /// Chooses `name` in `#preset` as a user would (a click on its option).
    pub async fn choose_preset(&self, name: &str) -> anyhow::Result<()> {
        let option = format!("#preset option[value=\"{name}\"]");
        self.element(&option).await?.click().await
    }

    /// Replaces the text of `#case-text` by `case`.
    pub async fn type_case(&self, case: &str) -> anyhow::Result<()> {
        let area = self.element("#case-text").await?;
        area.clear().await?;
        area.send_keys(case).await
    }

    /// Presses `#submit`, then waits until a job of an id not in `before` appears in the
    /// jobs table or its page opens; returns its id.
    pub async fn submit(&self, before: &[String]) -> anyhow::Result<String> {
        self.element("#submit").await?.click().await?;
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(20) {
            let url = self.session.current_url().await?;
            if let Some(id) = url.split("#/job/").nth(1) {
                return Ok(id.to_string());
            }
            for row in self.session.find_all("#jobs tbody tr[data-job-id]").await? {
                match row.attribute("data-job-id").await {
                    Ok(Some(id)) if !before.contains(&id) => return Ok(id),
                    Err(e) if !is_stale(&e) => return Err(e),
                    _ => {}
                }
            }
            tokio::time::sleep(POLL).await;
        }
        bail!("no new job appeared after #submit")
    }

    /// `window.sphDashboard`'s state (`null` before the page made it).
    pub async fn state(&self) -> anyhow::Result<Value> {
        self.session
            .execute("return window.sphDashboard ?? null;", vec![])
            .await
    }

    /// Sets `#replay-slider` to `index` and fires `input`, as dragging it does.
    pub async fn set_replay(&self, index: u64) -> anyhow::Result<()> {
        let slider = self.element("#replay-slider").await?;
        let script = "const s = arguments[0]; s.value = String(arguments[1]); \
                      s.dispatchEvent(new Event('input', {bubbles: true})); return s.value;";
        let value = self
            .session
            .execute(script, vec![slider.as_argument(), index.into()])
            .await?;
        anyhow::ensure!(
            value.as_str() == Some(index.to_string().as_str()),
            "#replay-slider took {value} instead of {index} (out of its range?)"
        );
        Ok(())
    }

    /// Saves the page's picture, HTML and console log under the target's temporary folder
    /// for a failed test to show; returns where (or why not).
    pub async fn dump(&self, test: &str) -> String {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(test);
        let saved = async {
            std::fs::create_dir_all(&dir)?;
            std::fs::write(dir.join("page.png"), self.session.screenshot().await?)?;
            let html = self
                .session
                .execute("return document.documentElement.outerHTML;", vec![])
                .await?;
            std::fs::write(dir.join("page.html"), html.as_str().unwrap_or_default())?;
            let log: Vec<String> = self
                .session
                .browser_log()
                .await?
                .into_iter()
                .map(|e| format!("{} {}", e.level, e.message))
                .collect();
            std::fs::write(dir.join("console.txt"), log.join("\n"))?;
            anyhow::Ok(())
        };
        match saved.await {
            Ok(()) => dir.display().to_string(),
            Err(e) => format!("not saved: {e:#}"),
        }
    }

    /// Reads the console's errors since the last read: each must contain one of `expected`
    /// (the logged failure of a request the test made fail on purpose, say).
    pub async fn expect_console_errors(&self, expected: &[&str]) -> anyhow::Result<()> {
        let unexpected: Vec<String> = self
            .console_errors()
            .await?
            .into_iter()
            .filter(|e| !expected.iter().any(|x| e.contains(x)))
            .collect();
        anyhow::ensure!(unexpected.is_empty(), "console errors: {unexpected:#?}");
        Ok(())
    }

    /// The console's errors (level SEVERE) since the last call.
    pub async fn console_errors(&self) -> anyhow::Result<Vec<String>> {
        Ok(self
            .session
            .browser_log()
            .await?
            .into_iter()
            .filter(|e| e.level == "SEVERE")
            .map(|e| e.message)
            .collect())
    }
}
