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
#[path = "browser/webdriver.rs"]
mod webdriver;

use std::time::Duration;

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
    first.open("#/").await.unwrap();
    first.use_token(TOKEN).await.unwrap();

    shows_the_pointer_of_an_invalid_case(&server, &first).await;
    let id = submit_sod_1d(&first).await;
    first.open(&format!("#/job/{id}")).await.unwrap();
    // The second browser joins once the first has seen steps: while it runs or after.
    first
        .wait_number("#chart-energy", "data-points", RUN_TIMEOUT, |n| n > 0.0)
        .await
        .unwrap();
    let late = Dashboard {
        session: driver.session(1280, 800).await.unwrap(),
        origin: server.url(""),
    };
    late.open("#/").await.unwrap();
    late.use_token(TOKEN).await.unwrap();
    late.open(&format!("#/job/{id}")).await.unwrap();

    first
        .wait_text("#job-status", RUN_TIMEOUT, |s| s.trim() == "succeeded")
        .await
        .unwrap();
    let steps = diagnostics_lines(&server, &id).await;
    assert!(steps > 10, "sod_1d ran {steps} steps");
    for (who, page) in [("first", &first), ("late", &late)] {
        page.wait_text("#job-status", CATCH_UP, |s| s.trim() == "succeeded")
            .await
            .unwrap();
        let points = page
            .wait_number("#chart-energy", "data-points", CATCH_UP, |n| {
                n == steps as f64
            })
            .await
            .unwrap_or_else(|e| panic!("{who} browser: {e:#}; /diagnostics has {steps} lines"));
        assert_eq!(points, steps as f64);
        let state = page.state().await.unwrap();
        assert_eq!(
            state["ready"], true,
            "{who} browser: window.sphDashboard = {state}"
        );
    }

    the_particles_are_drawn(&first).await;
    the_replay_slider_changes_the_frame(&first).await;

    for (who, page) in [("first", first), ("late", late)] {
        let errors = page.console_errors().await.unwrap();
        assert!(errors.is_empty(), "{who} browser's console: {errors:#?}");
        page.session.quit().await.unwrap();
    }
    drop(driver);
    server.stop().await;
}

/// Pastes an invalid case: its 422's pointer appears as `#submit-errors li[data-pointer]`.
async fn shows_the_pointer_of_an_invalid_case(server: &Server, page: &Dashboard) {
    let r = server
        .http
        .post(server.url("/v1/jobs"))
        .bearer_auth(TOKEN)
        .body(INVALID_CASE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let problem: serde_json::Value = r.json().await.unwrap();
    let error = &problem["errors"][0];
    let pointer = error["pointer"].as_str().unwrap();
    let detail = error["detail"].as_str().unwrap();

    page.type_case(INVALID_CASE).await.unwrap();
    page.element("#submit")
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let item = format!("#submit-errors li[data-pointer=\"{pointer}\"]");
    let text = page
        .wait_text(&item, CATCH_UP, |t| t.contains(detail))
        .await
        .unwrap();
    assert!(text.contains(detail), "{text:?} lacks {detail:?}");
    let listed = server.get_as("/v1/jobs", TOKEN).await;
    let listed: serde_json::Value = listed.json().await.unwrap();
    assert_eq!(listed["jobs"].as_array().map(Vec::len), Some(0));
}

/// Chooses the sod_1d preset in the form and submits it; returns the job's id.
async fn submit_sod_1d(page: &Dashboard) -> String {
    page.open("#/").await.unwrap();
    page.choose_preset("sod_1d").await.unwrap();
    let area = page.element("#case-text").await.unwrap();
    let started = std::time::Instant::now();
    // The preset's text arrives from /v1/presets/sod_1d.
    while !area
        .property("value")
        .await
        .unwrap()
        .as_str()
        .is_some_and(|v| v.contains("\"sod_1d\""))
    {
        assert!(
            started.elapsed() < CATCH_UP,
            "#case-text never held the sod_1d preset"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    page.submit(&[]).await.unwrap()
}

/// Lines of `/v1/jobs/{id}/diagnostics`: one per step.
async fn diagnostics_lines(server: &Server, id: &str) -> usize {
    let r = server
        .get_as(&format!("/v1/jobs/{id}/diagnostics"), TOKEN)
        .await;
    assert_eq!(r.status(), StatusCode::OK);
    r.text().await.unwrap().lines().count()
}

/// The particle canvas shows points: its pixels are not all its background's colour.
async fn the_particles_are_drawn(page: &Dashboard) {
    let drawn = page
        .wait_number("#particles", "data-drawn", CATCH_UP, |n| n > 0.0)
        .await
        .unwrap();
    let canvas = page.element("#particles").await.unwrap();
    let picture = Picture::decode(&canvas.screenshot().await.unwrap()).unwrap();
    let marked = picture.drawn_pixels();
    assert!(
        marked >= 50,
        "{drawn} particles drawn, yet {marked} pixels of {}×{} differ from the background",
        picture.width,
        picture.height
    );
}

/// Moving `#replay-slider` to another frame draws that frame.
async fn the_replay_slider_changes_the_frame(page: &Dashboard) {
    let slider = page.element("#replay-slider").await.unwrap();
    let max: u64 = slider
        .attribute("max")
        .await
        .unwrap()
        .and_then(|m| m.parse().ok())
        .expect("#replay-slider has a numeric max");
    assert!(
        max >= 2,
        "sod_1d records 21 frames; the slider ends at {max}"
    );
    let shown = page
        .wait_number("#particles", "data-frame-index", CATCH_UP, |_| true)
        .await
        .unwrap() as u64;
    let canvas = page.element("#particles").await.unwrap();
    let before = Picture::decode(&canvas.screenshot().await.unwrap()).unwrap();
    let target = if shown == 0 { max } else { 0 };
    page.set_replay(target).await.unwrap();
    page.wait_number("#particles", "data-frame-index", CATCH_UP, |k| {
        k == target as f64
    })
    .await
    .unwrap();
    // Drawing follows the attribute within a frame or two.
    tokio::time::sleep(Duration::from_millis(300)).await;
    let after = Picture::decode(&canvas.screenshot().await.unwrap()).unwrap();
    let changed = before.differing_pixels(&after).unwrap();
    assert!(
        changed >= 50,
        "frame {shown} and frame {target} differ in only {changed} pixels"
    );
    let t = page
        .wait_text("#frame-t", CATCH_UP, |t| !t.trim().is_empty())
        .await
        .unwrap();
    assert!(!t.is_empty());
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
