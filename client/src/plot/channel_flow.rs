//! Poiseuille and Couette flow: the velocity profile across the channel (the slab means `sph
//! run` measures) at a few recorded times against the series solution at those times, and each
//! slab's error, in units of the steady peak speed.

use plotters::coord::Shift;
use plotters::prelude::*;
use sph_engine::reference::channel_flow::ChannelDrive;
use sph_engine::Frame;
use sph_runner::reference::ChannelSlabs;

use super::chart::{xy_chart, Panel, Series, Style, BLACK, PALETTE};
use super::{short, Comparison};

/// Samples of the series across the channel.
const SERIES_SAMPLES: usize = 201;
/// Profiles drawn: at most this many recorded times.
const PROFILES: u32 = 5;

/// The frames to draw: the recorded ones nearest to `t_end / 2^k`, k = 0 … PROFILES − 1 (the
/// flow approaches its steady state exponentially, so halving times show it developing
/// evenly), after the start (at rest), each once, in time order.
fn profile_frames(frames: &[Frame]) -> Vec<&Frame> {
    let moving: Vec<&Frame> = frames.iter().filter(|f| f.t > 0.0).collect();
    let Some(end) = moving.last().map(|f| f.t) else {
        return Vec::new();
    };
    let mut chosen: Vec<&Frame> = Vec::new();
    for k in 0..PROFILES {
        let target = end / f64::from(2u32.pow(k));
        let nearest = moving
            .iter()
            .min_by(|a, b| (a.t - target).abs().total_cmp(&(b.t - target).abs()))
            .copied();
        if let Some(f) = nearest.filter(|f| !chosen.iter().any(|c| std::ptr::eq(*c, *f))) {
            chosen.push(f);
        }
    }
    chosen.sort_by(|a, b| a.t.total_cmp(&b.t));
    chosen
}

impl Comparison for ChannelSlabs {
    const HEIGHT: u32 = 480;

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        _last: &Frame,
        frames: &[Frame],
    ) -> anyhow::Result<()> {
        let (channel, slabs) = (&self.channel, self.slabs);
        let panels = area.split_evenly((1, 2));
        let (l, peak) = (channel.width, channel.peak_speed());
        let (flow, peak_desc) = match channel.drive {
            ChannelDrive::Poiseuille { .. } => ("Poiseuille", "v / (F L²/8ν)"),
            ChannelDrive::Couette { .. } => ("Couette", "v / V₀"),
        };
        let chosen = profile_frames(frames);
        let mut profiles = Vec::new();
        let mut errors = Vec::new();
        // One legend entry for the SPH dots of every time; the times are the series' colours.
        profiles.push(Series::new(
            "SPH (slab means)",
            BLACK,
            Style::Dots(3),
            Vec::new(),
        ));
        for (k, f) in chosen.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let e = channel.errors(f, slabs);
            let label = format!("t = {}", short(f.t));
            profiles.push(Series::new(
                format!("series, {label}"),
                color,
                Style::Line,
                channel
                    .exact_profile(f.t, SERIES_SAMPLES)
                    .into_iter()
                    .map(|(y, v)| (y / l, v / peak))
                    .collect(),
            ));
            profiles.push(
                Series::new(
                    "",
                    color,
                    Style::Dots(3),
                    e.bins.iter().map(|b| (b.y / l, b.v / peak)).collect(),
                )
                .unlabelled(),
            );
            errors.push(Series::new(
                format!("{label} (max {:.2} %)", 100.0 * e.max),
                color,
                Style::LineDots(3),
                e.bins
                    .iter()
                    .map(|b| (b.y / l, 100.0 * (b.v - b.exact) / peak))
                    .collect(),
            ));
        }
        let caption = format!("{flow}: velocity across the channel, SPH against the series");
        xy_chart(
            &panels[0],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(&caption, "y / L", peak_desc)
            },
            &profiles,
            None,
        )?;
        let caption = format!("{flow}: SPH − series in each slab");
        xy_chart(
            &panels[1],
            &Panel {
                y_include: &[0.0],
                ..Panel::new(&caption, "y / L", "% of the steady peak speed")
            },
            &errors,
            None,
        )
    }
}
