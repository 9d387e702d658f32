//! A page replaced while its requests are in flight stays quiet: the answers that arrive after
//! the user moved on render nothing and throw nothing (a CI run once saw the jobs list's
//! refresh look for `#jobs` on a job's page). The page's `fetch` is wrapped so that the test
//! holds chosen answers until it has navigated away, which makes each race happen every run.

use std::time::{Duration, Instant};

use anyhow::{bail, ensure, Context};

use super::dashboard::Dashboard;

/// Wraps `window.fetch` once: an answer to a URL matching `__sphHold.pattern` waits in
/// `__sphHold.waiting` until the test releases it. `arguments[0]` is the pattern (`null`:
/// hold nothing).
const HOLD: &str = "if (!window.__sphHold) {
    const real = window.fetch;
    const hold = window.__sphHold = { pattern: null, waiting: [] };
    window.fetch = (input, init) => {
      const answer = real(input, init);
      const url = String(input instanceof Request ? input.url : input);
      if (!hold.pattern || !hold.pattern.test(url)) return answer;
      return answer.then((r) => new Promise((resolve) => hold.waiting.push(() => resolve(r))));
    };
  }
  window.__sphHold.pattern = arguments[0] === null ? null : new RegExp(arguments[0]);";

/// Lets the first `arguments[0]` held answers (all of them when `null`) through; returns how
/// many.
const RELEASE: &str = "const waiting = window.__sphHold.waiting;
  const count = arguments[0] === null ? waiting.length : Math.min(arguments[0], waiting.length);
  waiting.splice(0, count).forEach((resolve) => resolve());
  return count;";

/// Long enough for a released answer's continuation to run (its body is already here).
const SETTLE: Duration = Duration::from_millis(300);

/// The longest the test waits for the page to ask for what it holds.
const ASKED: Duration = Duration::from_secs(10);

/// `page` on any route of a finished job `id`, its console read: each stale continuation of
/// the jobs list and of a job's page, and a quick back and forth between them.
pub async fn stale_pages_stay_quiet(page: &Dashboard, id: &str) -> anyhow::Result<()> {
    let job = format!("#/job/{id}");
    hold(page, None).await?;

    // The jobs list's periodic refresh answered once a job's page has replaced the list.
    page.navigate("#/").await?;
    hold(page, Some(r"/v1/jobs\?")).await?;
    wait_held(page, 1)
        .await
        .context("the jobs list's refresh")?;
    hold(page, None).await?;
    page.navigate(&job).await?;
    release(page, None).await?;
    expect_quiet(page, "the jobs list's refresh answered on a job's page").await?;

    // The finished job's replay list answered once the jobs list has replaced its page
    // (the page's own list, which it waits for before it is ready, is let through).
    page.navigate("#/").await?;
    hold(page, Some(&format!(r"/v1/jobs/{id}/frames\?"))).await?;
    page.set_route(&job).await?;
    wait_held(page, 1)
        .await
        .context("the job page's frame list")?;
    release(page, Some(1)).await?;
    wait_held(page, 1)
        .await
        .context("the replay's frame list")?;
    hold(page, None).await?;
    page.navigate("#/").await?;
    release(page, None).await?;
    expect_quiet(page, "the replay's frame list answered on the jobs list").await?;

    // Back and forth without waiting, a bounded number of times, then the job's page whole.
    for _ in 0..5 {
        page.set_route(&job).await?;
        page.set_route("#/").await?;
    }
    page.navigate(&job).await?;
    page.wait_text("#job-status", Duration::from_secs(15), |s| {
        s.trim() == "succeeded"
    })
    .await?;
    page.wait_number("#particles", "data-drawn", Duration::from_secs(15), |n| {
        n > 0.0
    })
    .await?;
    tokio::time::sleep(SETTLE).await;
    expect_quiet(
        page,
        "five quick trips between the jobs list and a job's page",
    )
    .await
}

async fn hold(page: &Dashboard, pattern: Option<&str>) -> anyhow::Result<()> {
    page.session.execute(HOLD, vec![pattern.into()]).await?;
    Ok(())
}

async fn release(page: &Dashboard, count: Option<u64>) -> anyhow::Result<()> {
    page.session.execute(RELEASE, vec![count.into()]).await?;
    tokio::time::sleep(SETTLE).await;
    Ok(())
}

/// Waits until at least `count` answers are held.
async fn wait_held(page: &Dashboard, count: u64) -> anyhow::Result<()> {
    let started = Instant::now();
    loop {
        let held = page
            .session
            .execute("return window.__sphHold.waiting.length;", vec![])
            .await?;
        if held.as_u64().is_some_and(|n| n >= count) {
            return Ok(());
        }
        if started.elapsed() > ASKED {
            bail!("{held} answers held after {ASKED:?}; {count} expected");
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

/// Neither the console nor the page's own error list (`window.sphDashboard.errors`) holds an
/// error since the last look.
async fn expect_quiet(page: &Dashboard, after: &str) -> anyhow::Result<()> {
    page.expect_console_errors(&[])
        .await
        .with_context(|| format!("after {after}"))?;
    let state = page.state().await?;
    let errors = state["errors"].as_array().context("sphDashboard.errors")?;
    ensure!(errors.is_empty(), "after {after}: page errors {errors:?}");
    Ok(())
}
