//! Poiseuille and Couette flow: the velocity profile across the channel (the slab means `sph
//! run` measures) at a few recorded times against the series solution at those times, and each
//! slab's error, in units of the steady peak speed.

use sph_engine::reference::channel_flow::{ChannelDrive, ChannelProfileErrors};
use sph_engine::Frame;

use super::{short, Comparison, Layout, Panel, Series, BLACK, PALETTE};
use crate::reference::ChannelSlabs;

/// Samples of the series across the channel.
const SERIES_SAMPLES: usize = 201;
/// Profiles drawn: at most this many recorded times.
const PROFILES: u32 = 5;

/// The frames to draw, as indices into `times`: the recorded ones nearest to `t_end / 2^k`,
/// k = 0 … PROFILES − 1 (the flow approaches its steady state exponentially, so halving times
/// show it developing evenly), after the start (at rest), each once, in time order.
fn profile_frames(times: &[f64]) -> Vec<usize> {
    let moving: Vec<usize> = (0..times.len()).filter(|&k| times[k] > 0.0).collect();
    let Some(end) = moving.last().map(|&k| times[k]) else {
        return Vec::new();
    };
    let mut chosen: Vec<usize> = Vec::new();
    for k in 0..PROFILES {
        let target = end / f64::from(2u32.pow(k));
        let nearest = moving
            .iter()
            .min_by(|&&a, &&b| {
                (times[a] - target)
                    .abs()
                    .total_cmp(&(times[b] - target).abs())
            })
            .copied();
        if let Some(f) = nearest.filter(|f| !chosen.contains(f)) {
            chosen.push(f);
        }
    }
    chosen.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
    chosen
}

impl Comparison for ChannelSlabs {
    /// The slab means of the frame (a few dozen slabs).
    type Sample = ChannelProfileErrors;
    const LAYOUT: Layout = Layout {
        columns: 2,
        row_height: 480,
    };

    fn panel_sample(&self, frame: &Frame) -> ChannelProfileErrors {
        self.channel.errors(frame, self.slabs)
    }

    fn panels(&self, _last: &Frame, samples: &[(f64, ChannelProfileErrors)]) -> Vec<Panel> {
        let channel = &self.channel;
        let (l, peak) = (channel.width, channel.peak_speed());
        let (flow, peak_desc) = match channel.drive {
            ChannelDrive::Poiseuille { .. } => ("Poiseuille", "v / (F L²/8ν)"),
            ChannelDrive::Couette { .. } => ("Couette", "v / V₀"),
        };
        let times: Vec<f64> = samples.iter().map(|(t, _)| *t).collect();
        // One legend entry for the SPH dots of every time; the times are the series' colours.
        let mut profiles = vec![Series::dots("SPH (slab means)", BLACK, 3, Vec::new())];
        let mut errors = Vec::new();
        for (k, &chosen) in profile_frames(&times).iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            let (t, e) = (&samples[chosen].0, &samples[chosen].1);
            let label = format!("t = {}", short(*t));
            profiles.push(Series::line(
                format!("series, {label}"),
                colour,
                channel
                    .exact_profile(*t, SERIES_SAMPLES)
                    .into_iter()
                    .map(|(y, v)| (y / l, v / peak))
                    .collect(),
            ));
            profiles.push(
                Series::dots(
                    "",
                    colour,
                    3,
                    e.bins.iter().map(|b| (b.y / l, b.v / peak)).collect(),
                )
                .unlabelled(),
            );
            errors.push(Series::measured(
                format!("{label} (max {:.2} %)", 100.0 * e.max),
                colour,
                3,
                e.bins
                    .iter()
                    .map(|b| (b.y / l, 100.0 * (b.v - b.exact) / peak))
                    .collect(),
            ));
        }
        let caption = format!("{flow}: velocity across the channel, SPH against the series");
        let profile = Panel::new(caption, "y / L", peak_desc)
            .with_zero()
            .with(profiles);
        let caption = format!("{flow}: SPH − series in each slab");
        let error = Panel::new(caption, "y / L", "% of the steady peak speed")
            .with_zero()
            .with(errors);
        vec![profile, error]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_halve_back_from_the_end_each_once() {
        let times: Vec<f64> = (0..=20).map(|k| f64::from(k) * 0.05).collect();
        // Targets 1, 0.5, 0.25, 0.125, 0.0625: the last two nearest are 0.1 (or 0.15) and 0.05.
        let chosen: Vec<f64> = profile_frames(&times).iter().map(|&k| times[k]).collect();
        assert_eq!(chosen.len(), 5, "{chosen:?}");
        assert_eq!(chosen.last(), Some(&1.0));
        assert!(chosen.windows(2).all(|w| w[0] < w[1]), "{chosen:?}");
        assert!(
            profile_frames(&[0.0]).is_empty(),
            "at rest: nothing to show"
        );
    }
}
