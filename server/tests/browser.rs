//! The dashboard in a real browser: headless Chromium driven through chromedriver (WebDriver)
//! against a real sphd on 127.0.0.1:0, checked through the page's DOM contract
//! (docs/dashboard.md). Skipped, saying so, without chromium and chromedriver, unless
//! `SPH_REQUIRE_BROWSER=1` (CI), when that is a failure.
//!
//! The ignored tests are programs rather than checks: `screenshots` writes the README's
//! pictures, `figures` prints docs/dashboard.md's measurements (see there for the commands).

mod common;
#[path = "browser/dashboard.rs"]
mod dashboard;
#[path = "browser/figures.rs"]
mod figures;
#[path = "browser/pixels.rs"]
mod pixels;
#[path = "browser/screenshots.rs"]
mod screenshots;
#[path = "browser/stale_pages.rs"]
mod stale_pages;
#[path = "browser/webdriver.rs"]
mod webdriver;

use std::time::{Duration, Instant};

use anyhow::{ensure, Context};

use common::Server;
use dashboard::Dashboard;
use pixels::Picture;
use reqwest::StatusCode;

/// The token the test's sphd requires: the page must work through its token field.
const TOKEN: &str = "browser-test-token";

/// The longest the test waits for sod_1d to finish.
const RUN_TIMEOUT: Duration = Duration::from_secs(90);

/// How long the page has to catch up with what the server already holds.
const CATCH_UP: Duration = Duration::from_secs(15);

/// How Chromium logs the page's requests before it has the token (it learns that it needs
/// one from their 401).
const BEFORE_THE_TOKEN: &str = "the server responded with a status of 401 (Unauthorized)";

/// How Chromium logs the 422 of the invalid case.
const SUBMIT_422: &str =
    "/v1/jobs - Failed to load resource: the server responded with a status of 422";

/// An invalid case and the pointer of its error.
const INVALID_CASE: &str = r#"{"name": "bad", "dimension": 1,
 "domain": {"min": [0.0], "max": [1.0], "boundaries": ["wall"]},
 "particles": [{"box": {"min": [0.0], "max": [1.0]}, "spacing": 0.01, "density": 1.0, "pressure": 1.0}],
 "physics": {"eos": {"ideal_gas": {"gamma": 1.4}}},
 "time": {"end": -1.0}}"#;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_dashboard_in_a_real_browser() {
    let Some(tools) = dashboard::tools_or_skip("the_dashboard_in_a_real_browser") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut config = common::config(dir.path());
    config.token = Some(TOKEN.into());
    let server = Server::start(config).await;
    let driver = webdriver::Driver::start(&tools).await.unwrap();
    let first = Dashboard {
        session: driver.session(1280, 800).await.unwrap(),
        origin: server.url(""),
    };
    if let Err(e) = check_the_dashboard(&server, &driver, &first).await {
        let picture = first.dump("the_dashboard_in_a_real_browser").await;
        panic!("{e:#}\n(the first browser's page, console and picture: {picture})");
    }
    first.session.quit().await.unwrap();
    drop(driver);
    server.stop().await;
}

/// The checks, in the order a user meets them.
async fn check_the_dashboard(
    server: &Server,
    driver: &webdriver::Driver,
    first: &Dashboard,
) -> anyhow::Result<()> {
    first.open("#/").await?;
    first.use_token(TOKEN).await?;
    first.expect_console_errors(&[BEFORE_THE_TOKEN]).await?;
    shows_the_pointer_of_an_invalid_case(server, first).await?;
    let id = submit_sod_1d(first).await?;
    first.open(&format!("#/job/{id}")).await?;
    // The second browser joins once the first has seen steps: while it runs or after.
    first
        .wait_number("#chart-energy", "data-points", RUN_TIMEOUT, |n| n > 0.0)
        .await?;
    let late = Dashboard {
        session: driver.session(1280, 800).await?,
        origin: server.url(""),
    };
    let checked = check_late_and_after(server, first, &late, &id).await;
    if checked.is_err() {
        let picture = late.dump("the_dashboard_late_browser").await;
        eprintln!("the late browser's page, console and picture: {picture}");
    }
    checked?;
    late.session.quit().await
}

/// The late browser's view against the first's and the server's, then the replay.
async fn check_late_and_after(
    server: &Server,
    first: &Dashboard,
    late: &Dashboard,
    id: &str,
) -> anyhow::Result<()> {
    late.open("#/").await?;
    late.use_token(TOKEN).await?;
    late.expect_console_errors(&[BEFORE_THE_TOKEN]).await?;
    late.open(&format!("#/job/{id}")).await?;

    first
        .wait_text("#job-status", RUN_TIMEOUT, |s| s.trim() == "succeeded")
        .await?;
    let steps = diagnostics_lines(server, id).await?;
    ensure!(steps > 10, "sod_1d ran {steps} steps");
    for (who, page) in [("first", first), ("late", late)] {
        page.wait_text("#job-status", CATCH_UP, |s| s.trim() == "succeeded")
            .await
            .with_context(|| format!("the {who} browser"))?;
        page.wait_number("#chart-energy", "data-points", CATCH_UP, |n| {
            n == steps as f64
        })
        .await
        .with_context(|| format!("the {who} browser; /diagnostics has {steps} lines"))?;
        let state = page.state().await?;
        ensure!(
            state["ready"] == true,
            "the {who} browser: window.sphDashboard = {state}"
        );
    }

    the_particles_are_drawn(first).await?;
    the_replay_slider_changes_the_frame(first).await?;

    for (who, page) in [("first", first), ("late", late)] {
        page.expect_console_errors(&[])
            .await
            .with_context(|| format!("the {who} browser"))?;
    }
    stale_pages::stale_pages_stay_quiet(first, id)
        .await
        .context("the first browser")
}

/// Pastes an invalid case: its 422's pointer appears as `#submit-errors li[data-pointer]`.
async fn shows_the_pointer_of_an_invalid_case(
    server: &Server,
    page: &Dashboard,
) -> anyhow::Result<()> {
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .bearer_auth(TOKEN)
        .body(INVALID_CASE)
        .send()
        .await?;
    ensure!(r.status() == StatusCode::UNPROCESSABLE_ENTITY, "{r:?}");
    let problem: serde_json::Value = r.json().await?;
    let error = &problem["errors"][0];
    let pointer = error["pointer"].as_str().context("a pointer")?;
    let detail = error["detail"].as_str().context("a detail")?;

    page.type_case(INVALID_CASE).await?;
    page.element("#submit").await?.click().await?;
    let item = format!("#submit-errors li[data-pointer=\"{pointer}\"]");
    page.wait_text(&item, CATCH_UP, |t| t.contains(detail))
        .await
        .with_context(|| format!("the 422 names {pointer}: {detail}"))?;
    // Chromium logs every answer of 400 and beyond; this one was asked for.
    page.expect_console_errors(&[SUBMIT_422]).await?;
    let listed: serde_json::Value = server.get_as("/v1/jobs", TOKEN).await.json().await?;
    ensure!(
        listed["jobs"].as_array().map(Vec::len) == Some(0),
        "an invalid case made a job: {listed}"
    );
    Ok(())
}

/// Chooses the sod_1d preset in the form and submits it; returns the job's id.
async fn submit_sod_1d(page: &Dashboard) -> anyhow::Result<String> {
    page.open("#/").await?;
    page.choose_preset("sod_1d").await?;
    let area = page.element("#case-text").await?;
    let started = Instant::now();
    // The preset's text arrives from /v1/presets/sod_1d.
    while !area
        .property("value")
        .await?
        .as_str()
        .is_some_and(|v| v.contains("\"sod_1d\""))
    {
        ensure!(
            started.elapsed() < CATCH_UP,
            "#case-text never held the sod_1d preset"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    page.submit(&[]).await
}

/// Lines of `/v1/jobs/{id}/diagnostics`: one per step.
async fn diagnostics_lines(server: &Server, id: &str) -> anyhow::Result<usize> {
    let r = server
        .get_as(&format!("/v1/jobs/{id}/diagnostics"), TOKEN)
        .await;
    ensure!(r.status() == StatusCode::OK, "{r:?}");
    Ok(r.text().await?.lines().count())
}

/// The particle canvas shows points: its pixels are not all its background's colour.
async fn the_particles_are_drawn(page: &Dashboard) -> anyhow::Result<()> {
    let drawn = page
        .wait_number("#particles", "data-drawn", CATCH_UP, |n| n > 0.0)
        .await?;
    let canvas = page.element("#particles").await?;
    let picture = Picture::decode(&canvas.screenshot().await?)?;
    let marked = picture.drawn_pixels();
    ensure!(
        marked >= 50,
        "{drawn} particles drawn, yet {marked} pixels of {}×{} differ from the background",
        picture.width,
        picture.height
    );
    Ok(())
}

/// Moving `#replay-slider` to another frame draws that frame.
async fn the_replay_slider_changes_the_frame(page: &Dashboard) -> anyhow::Result<()> {
    let slider = page.element("#replay-slider").await?;
    let max: u64 = slider
        .attribute("max")
        .await?
        .and_then(|m| m.parse().ok())
        .context("#replay-slider has no numeric max")?;
    ensure!(
        max >= 2,
        "sod_1d records 21 frames; the slider ends at {max}"
    );
    let shown = page
        .wait_number("#particles", "data-frame-index", CATCH_UP, |_| true)
        .await? as u64;
    let canvas = page.element("#particles").await?;
    let before = Picture::decode(&canvas.screenshot().await?)?;
    let target = if shown == 0 { max } else { 0 };
    page.set_replay(target).await?;
    page.wait_number("#particles", "data-frame-index", CATCH_UP, |k| {
        k == target as f64
    })
    .await?;
    // Drawing follows the attribute within a frame or two.
    tokio::time::sleep(Duration::from_millis(300)).await;
    let after = Picture::decode(&canvas.screenshot().await?)?;
    let changed = before.differing_pixels(&after)?;
    ensure!(
        changed >= 50,
        "frame {shown} and frame {target} differ in only {changed} pixels"
    );
    page.wait_text("#frame-t", CATCH_UP, |t| !t.trim().is_empty())
        .await?;
    Ok(())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "writes docs/screenshots/*.png (SPH_SCREENSHOTS=DIR elsewhere); run by hand"]
async fn screenshots() {
    if let Some(tools) = dashboard::tools_or_skip("screenshots") {
        screenshots::take(&tools).await.unwrap();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "prints docs/dashboard.md's figures; run by hand, takes minutes"]
async fn figures() {
    if let Some(tools) = dashboard::tools_or_skip("figures") {
        figures::measure(&tools).await.unwrap();
    }
}
