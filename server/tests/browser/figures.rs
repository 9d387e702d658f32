//! docs/dashboard.md's figures, measured in the real browser: time to the first chart on a
//! running job's page, and the fetch and draw time of one 3D frame of 1e5 and 1e6 particles
//! with the page's memory after it. Printed, to be copied into the document.

use std::time::{Duration, Instant};

use anyhow::{ensure, Context};
use serde_json::{json, Value};

use super::common::Server;
use super::dashboard::Dashboard;
use super::webdriver::{Driver, Tools};

/// The longest a run or a draw is waited for.
const TIMEOUT: Duration = Duration::from_secs(900);

/// The particle counts whose frames are measured.
const SIZES: [f64; 2] = [1e5, 1e6];

/// Runs in the page: calls back with `performance.now()` (ms since the navigation) once
/// `#chart-energy` holds a point, polling every animation frame.
const FIRST_CHART: &str = "const done = arguments[arguments.length - 1];
  const look = () => {
    const c = document.querySelector('#chart-energy');
    if (c && Number(c.getAttribute('data-points')) > 0) { done(performance.now()); }
    else { requestAnimationFrame(look); }
  };
  look();";

/// Runs in the page: the last frame fetch's timing, the last draw, one more render of the
/// view waited for to the end (a pixel read back: WebGL works asynchronously) when the page
/// exposes its view, and the JS heap.
const FRAME_FIGURES: &str = "const frames = performance.getEntriesByType('resource')
    .filter(e => /\\/frames\\/[^/?]+/.test(e.name) && !e.name.includes('kind=boundary'));
  const last = frames[frames.length - 1];
  const page = window.sphDashboard && window.sphDashboard.page;
  const view = page && page.viewer && page.viewer.view;
  let render_ms = null;
  if (view && view.renderer && view.render) {
    const gl = view.renderer.getContext();
    const started = performance.now();
    view.render();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    render_ms = performance.now() - started;
  }
  return {
    render_ms,
    fetch_ms: last ? last.responseEnd - last.startTime : null,
    bytes: last ? last.encodedBodySize : null,
    url: last ? last.name : null,
    draw_ms: window.sphDashboard ? window.sphDashboard.lastDrawMs : null,
    heap: performance.memory ? performance.memory.usedJSHeapSize : null,
  };";

/// Measures and prints.
pub async fn measure(tools: &Tools) -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let mut config = super::common::config(dir.path());
    config.threads = 2;
    let server = Server::start(config).await;
    let driver = Driver::start(tools).await?;

    let first_chart = time_to_first_chart(&server, &driver).await?;
    println!("time to first chart (running dam_break_2d): {first_chart:.0} ms after navigation");
    for n in SIZES {
        let f = frame_figures(&server, &driver, n).await?;
        println!(
            "3D frame of {:.0} particles: fetch {:.0} ms ({:.1} MB), draw {:.0} ms, \
             render to the last pixel {:.0} ms, JS heap {:.0} MB  [{}]",
            f["particles"].as_f64().unwrap_or(f64::NAN),
            f["fetch_ms"].as_f64().unwrap_or(f64::NAN),
            f["bytes"].as_f64().unwrap_or(f64::NAN) / 1e6,
            f["draw_ms"].as_f64().unwrap_or(f64::NAN),
            f["render_ms"].as_f64().unwrap_or(f64::NAN),
            f["heap"].as_f64().unwrap_or(f64::NAN) / 1e6,
            f["url"].as_str().unwrap_or("no frame fetch seen"),
        );
    }
    drop(driver);
    server.stop().await;
    Ok(())
}

fn preset(name: &str) -> anyhow::Result<Value> {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).with_context(|| path.clone())?;
    Ok(serde_json::from_str(&text)?)
}

/// Opens a running dam break's page in a fresh browser: ms until its first chart point.
async fn time_to_first_chart(server: &Server, driver: &Driver) -> anyhow::Result<f64> {
    let job = server.submit(&preset("dam_break_2d")?.to_string()).await;
    server.wait_until(&job.id, |j| j.step >= 20).await;
    let page = Dashboard {
        session: driver.session(1280, 800).await?,
        origin: server.url(""),
    };
    page.open(&format!("#/job/{}", job.id)).await?;
    let ms = page.session.execute_async(FIRST_CHART, vec![]).await?;
    page.session.quit().await?;
    server.cancel(&job.id).await;
    server.wait_finished(&job.id).await;
    ms.as_f64().context("no time from the page")
}

/// dam_break_3d with about `n` particles, run for one fixed step: its page's frame figures.
async fn frame_figures(server: &Server, driver: &Driver, n: f64) -> anyhow::Result<Value> {
    let mut case = preset("dam_break_3d")?;
    // The column is 1×2×1: m × 2m × m particles at spacing 1/m (a whole number of spacings).
    let m = (n / 2.0).cbrt().round();
    let n = 2.0 * m * m * m;
    case["particles"][0]["spacing"] = json!(1.0 / m);
    case["time"] = json!({"end": 1e-5, "dt": 1e-5});
    case["name"] = json!(format!("dam_break_3d_{n:e}"));
    let job = server.submit(&case.to_string()).await;
    let started = Instant::now();
    while !server.job(&job.id).await.status.is_terminal() {
        ensure!(started.elapsed() < TIMEOUT, "the {n:e} run did not finish");
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    let info = server.job(&job.id).await;
    ensure!(
        info.status == sph_proto::JobStatus::Succeeded,
        "the {n:e} run: {info:?}"
    );
    let page = Dashboard {
        session: driver.session(1280, 800).await?,
        origin: server.url(""),
    };
    page.open(&format!("#/job/{}", job.id)).await?;
    let drawn = page
        .wait_number("#particles", "data-drawn", TIMEOUT, |d| d == n)
        .await?;
    // lastDrawMs is set once the draw is done; a moment for the frame after.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let mut figures = page.session.execute(FRAME_FIGURES, vec![]).await?;
    figures["particles"] = json!(drawn);
    let errors = page.console_errors().await?;
    ensure!(errors.is_empty(), "console errors: {errors:?}");
    page.session.quit().await?;
    Ok(figures)
}
