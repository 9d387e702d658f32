//! The README's pictures of the dashboard at 1280×800: the jobs page with jobs in every
//! state, a 2D dam break while it runs (at half the preset's spacing, so that it still runs
//! when the picture is taken), and a 3D dam break. Written to `$SPH_SCREENSHOTS`, or
//! docs/screenshots/ of the repository.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{ensure, Context};
use sph_proto::JobStatus;

use super::common::Server;
use super::dashboard::Dashboard;
use super::pixels::Picture;
use super::webdriver::{Driver, Tools};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 800;

/// The longest a picture's run is waited for.
const RUN_TIMEOUT: Duration = Duration::from_secs(600);

fn preset(name: &str) -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/");
    std::fs::read_to_string(format!("{path}{name}.json")).expect("the preset exists")
}

fn out_dir() -> PathBuf {
    std::env::var_os("SPH_SCREENSHOTS").map_or_else(
        || PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/screenshots")),
        PathBuf::from,
    )
}

/// Takes the three pictures.
pub async fn take(tools: &Tools) -> anyhow::Result<()> {
    let out = out_dir();
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let dir = tempfile::tempdir()?;
    let mut config = super::common::config(dir.path());
    config.threads = 2;
    config.max_jobs = 2;
    let server = Server::start(config).await;
    let sod = server.submit(&preset("sod_1d")).await;
    server.wait_finished(&sod.id).await;
    let cancelled = server.submit(&preset("sod_2d")).await;
    server.cancel(&cancelled.id).await;
    // At half the preset's spacing (8712 particles, about a minute here instead of ten
    // seconds), so that the live picture is surely taken while it runs; cancelled once taken.
    let mut fine_2d: serde_json::Value = serde_json::from_str(&preset("dam_break_2d"))?;
    fine_2d["particles"][0]["spacing"] = serde_json::json!(1.0 / 66.0);
    let dam_2d = server.submit(&fine_2d.to_string()).await;
    let dam_3d = server.submit(&preset("dam_break_3d")).await;

    let driver = Driver::start(tools).await?;
    let page = Dashboard {
        session: driver.session(WIDTH, HEIGHT).await?,
        origin: server.url(""),
    };
    page.open("#/").await?;
    page.wait_text(
        &format!("#jobs tr[data-job-id=\"{}\"] td.status", dam_3d.id),
        Duration::from_secs(20),
        |s| s.trim() == "running",
    )
    .await?;
    save(&page, &out, "jobs.png").await?;

    page.open(&format!("#/job/{}", dam_2d.id)).await?;
    // Mid-run: a few frames in, the surge on its way.
    // Mid-run: the surge on its way (t ≥ 0.25 of 0.6), a frame drawn.
    server.wait_until(&dam_2d.id, |j| j.t >= 0.25).await;
    page.wait_number("#particles", "data-drawn", RUN_TIMEOUT, |n| n > 0.0)
        .await?;
    page.wait_number("#chart-energy", "data-points", RUN_TIMEOUT, |n| n > 0.0)
        .await?;
    save(&page, &out, "dam_break_2d.png").await?;
    let status = server.job(&dam_2d.id).await.status;
    ensure!(
        status == JobStatus::Running,
        "dam_break_2d is {status:?}, no longer running: not a live picture"
    );
    server.cancel(&dam_2d.id).await;

    let started = Instant::now();
    while !server.job(&dam_3d.id).await.status.is_terminal() {
        ensure!(
            started.elapsed() < RUN_TIMEOUT,
            "dam_break_3d did not finish"
        );
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    page.open(&format!("#/job/{}", dam_3d.id)).await?;
    page.wait_number("#particles", "data-drawn", RUN_TIMEOUT, |n| n > 0.0)
        .await?;
    // The WebGL view settles (orbit damping) within a moment.
    tokio::time::sleep(Duration::from_secs(1)).await;
    save(&page, &out, "dam_break_3d.png").await?;

    page.session.quit().await?;
    drop(driver);
    server.stop().await;
    Ok(())
}

/// Saves the page as `name` under `out`, checked to be WIDTH×HEIGHT.
async fn save(page: &Dashboard, out: &std::path::Path, name: &str) -> anyhow::Result<()> {
    // Charts and views draw on the next animation frames.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let png = page.session.screenshot().await?;
    let picture = Picture::decode(&png)?;
    ensure!(
        (picture.width, picture.height) == (WIDTH, HEIGHT),
        "{name}: the page is {}×{}",
        picture.width,
        picture.height
    );
    let path = out.join(name);
    std::fs::write(&path, png).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
