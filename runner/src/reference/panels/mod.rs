//! The panels comparing a run with its reference, as data ([`ReferencePanels`]): computed here
//! once, drawn by `sph plot` below the diagnostics and by the browser dashboard from
//! `GET /v1/jobs/{id}/reference`. Each reference makes its panels in its own file
//! ([`Comparison`]); [`PanelTracker`] follows the frames of a run up to the one shown, keeping
//! of each only what the panels need (a sample; the shown frame itself is the caller's).
//!
//! - [`shock_tube`]: the profiles along the tube against the exact Riemann solution;
//! - [`hydrostatic`]: the pressure against depth against `ρ0 g (H − z)`, and the errors in time;
//! - [`channel_flow`]: Poiseuille or Couette velocity profiles across the channel at several
//!   recorded times against the series solution at those times;
//! - [`dam_break`]: the surge front `Z/a` against `T = t·sqrt(2g/a)` from every frame against
//!   Martin & Moyce (1952);
//! - [`taylor_green`]: the maximum speed against time against `U e^{−8π² U t/(Re L)}`;
//! - [`lid_driven_cavity`]: u on the vertical centre line against Ghia et al. (1982);
//! - [`kelvin_helmholtz`]: ln M of the seeded mode against the linear growth;
//! - [`radial`]: Sedov–Taylor and Noh, the density against the distance from the centre.

pub mod channel_flow;
pub mod dam_break;
mod figure;
pub mod hydrostatic;
pub mod kelvin_helmholtz;
pub mod lid_driven_cavity;
pub mod radial;
mod range;
pub mod shock_tube;
pub mod taylor_green;

pub use figure::*;
pub use range::{bounds, padded};

use sph_engine::Frame;

use super::{CaseReference, Reference};

/// Most particles shown per profile panel (every k-th particle beyond that).
pub const MAX_PROFILE_PARTICLES: usize = 20_000;

/// A reference's panels. The runner's list of references
/// ([`each_reference!`](crate::each_reference)) is the list of comparisons, so a reference
/// without panels does not compile.
pub trait Comparison: Reference {
    /// What one output frame gives the panels, kept for every frame up to the one shown (`()`
    /// for a reference whose panels show that frame alone).
    type Sample;
    /// The grid of the panels.
    const LAYOUT: Layout;
    /// The sample of an output frame.
    fn panel_sample(&self, frame: &Frame) -> Self::Sample;
    /// The panels of the frame `last` (not empty) from the `(t, sample)` of every output frame
    /// up to it in time order (its own last).
    fn panels(&self, last: &Frame, samples: &[(f64, Self::Sample)]) -> Vec<Panel>;
}

/// A case's reference following the frames of a run up to the one whose panels are wanted.
pub struct PanelTracker<'r> {
    inner: Box<dyn Track + 'r>,
}

impl CaseReference {
    /// Follows a run's output frames for this reference's panels.
    pub fn panel_tracker(&self) -> PanelTracker<'_> {
        fn boxed<'r, R: Comparison + 'r>(reference: &'r R) -> Box<dyn Track + 'r> {
            Box::new(Tracked {
                reference,
                samples: Vec::new(),
                history: Vec::new(),
            })
        }
        PanelTracker {
            inner: crate::each_reference!(self, r => boxed(r)),
        }
    }
}

impl std::fmt::Debug for PanelTracker<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PanelTracker")
            .field("frames", &self.frames())
            .finish_non_exhaustive()
    }
}

impl PanelTracker<'_> {
    /// Takes the next output frame (every one, in time order).
    pub fn observe(&mut self, frame: &Frame) {
        self.inner.observe(frame);
    }

    /// How many frames it took.
    pub fn frames(&self) -> usize {
        self.inner.frames()
    }

    /// The panels and norms of `last`, the latest frame taken; no panels when it is empty.
    pub fn panels(&self, last: &Frame) -> ReferencePanels {
        self.inner.panels(last)
    }
}

/// [`PanelTracker`] for one reference, whichever it is.
trait Track {
    fn observe(&mut self, frame: &Frame);
    fn frames(&self) -> usize;
    fn panels(&self, last: &Frame) -> ReferencePanels;
}

struct Tracked<'r, R: Comparison> {
    reference: &'r R,
    samples: Vec<(f64, R::Sample)>,
    /// [`Reference::history_sample`]s, as [`super::RunReference`] keeps them for the norms.
    history: Vec<(f64, f64)>,
}

impl<R: Comparison> Track for Tracked<'_, R> {
    fn observe(&mut self, frame: &Frame) {
        let r = self.reference;
        self.samples.push((frame.t, r.panel_sample(frame)));
        if let Some(s) = r.history_sample(frame) {
            self.history.push((frame.t, s));
        }
    }

    fn frames(&self) -> usize {
        self.samples.len()
    }

    fn panels(&self, last: &Frame) -> ReferencePanels {
        let r = self.reference;
        let norms = r
            .norms_of_run(last, &self.history)
            .unwrap_or_default()
            .into_iter()
            .map(|(name, value)| Norm { name, value })
            .collect();
        let panels = if last.x.is_empty() {
            Vec::new()
        } else {
            r.panels(last, &self.samples)
        };
        ReferencePanels {
            reference: r.name(),
            frame: FrameAt {
                index: self.samples.len().saturating_sub(1),
                t: last.t,
            },
            norms,
            layout: R::LAYOUT,
            panels,
        }
    }
}

/// The panels of the last of a run's output `frames` (in time order) against `reference`;
/// `None` without frames.
pub fn panels_over(reference: &CaseReference, frames: &[Frame<'_>]) -> Option<ReferencePanels> {
    let mut tracker = reference.panel_tracker();
    frames.iter().for_each(|f| tracker.observe(f));
    Some(tracker.panels(frames.last()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::reference_errors_over;
    use sph_proto as proto;

    fn preset(name: &str) -> proto::Case {
        let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let json = std::fs::read_to_string(&path).expect("preset");
        proto::parse_case(&json, &Default::default()).expect("valid preset")
    }

    /// A row of particles along the floor, `length` long, moving at `speed`, at time `t`.
    fn row(t: f64, length: f64, speed: f64) -> Frame<'static> {
        let n = (length / 0.01) as usize;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..n {
            frame.x.to_mut().push([0.005 + 0.01 * i as f64, 0.005, 0.0]);
            frame
                .v
                .to_mut()
                .push([speed * (1.0 + i as f64 / n as f64), 0.0, 0.0]);
            frame.rho.to_mut().push(1000.0);
            frame.p.to_mut().push(0.0);
            frame.u.to_mut().push(0.0);
            frame.h.to_mut().push(0.013);
            frame.m.to_mut().push(0.1);
        }
        frame
    }

    fn series<'a>(panel: &'a Panel, name: &str) -> &'a Series {
        panel.series.iter().find(|s| s.name == name).expect(name)
    }

    #[test]
    fn a_history_reference_has_one_point_per_frame_and_the_runs_norms() {
        let case = preset("taylor_green_2d");
        let reference = CaseReference::from_case(&case).unwrap().unwrap();
        let frames: Vec<Frame<'static>> = (0..4)
            .map(|k| row(0.1 * k as f64, 0.5, 1.0 - 0.1 * k as f64))
            .collect();
        let shown = panels_over(&reference, &frames[..3]).unwrap();
        assert_eq!(shown.reference, "taylor_green");
        assert_eq!(shown.frame, FrameAt { index: 2, t: 0.2 });
        let speed = &shown.panels[0];
        assert_eq!(series(speed, "SPH").points.len(), 3);
        assert!(series(speed, "SPH").markers);
        // The norms are the run's up to that frame: its worst error over the three.
        let run = reference_errors_over(&case, &frames[..3]).unwrap();
        let norms: Vec<(&str, f64)> = shown.norms.iter().map(|n| (n.name, n.value)).collect();
        assert_eq!(norms, run.errors);
        assert_eq!(norms[0].0, "worst_max_speed_relative_error");
        let whole = panels_over(&reference, &frames).unwrap();
        assert_ne!(whole.norms, shown.norms, "a later frame has other norms");
    }

    #[test]
    fn the_dam_break_front_has_a_point_per_frame_with_fluid_on_the_floor() {
        let case = preset("dam_break_2d");
        let reference = CaseReference::from_case(&case).unwrap().unwrap();
        let mut frames: Vec<Frame<'static>> = (1..=5)
            .map(|k| row(0.05 * k as f64, 0.1 * k as f64, 0.0))
            .collect();
        frames.insert(
            2,
            Frame {
                t: 0.12,
                ..Frame::default()
            },
        );
        let mut tracker = reference.panel_tracker();
        frames.iter().for_each(|f| tracker.observe(f));
        assert_eq!(tracker.frames(), 6);
        let shown = tracker.panels(frames.last().unwrap());
        assert_eq!(
            shown.layout,
            Layout {
                columns: 2,
                row_height: 480
            }
        );
        assert_eq!(shown.panels[0].title, "Surge front");
        let front = &series(&shown.panels[0], "SPH").points;
        assert_eq!(front.len(), 5, "the empty frame has no front");
        assert!(front.windows(2).all(|w| w[0].1 < w[1].1), "{front:?}");
        let run = reference_errors_over(&case, &frames).unwrap();
        assert_eq!(shown.norms[0].name, run.errors[0].0);
    }

    #[test]
    fn an_empty_frame_has_no_panels() {
        let case = preset("sod_1d");
        let reference = CaseReference::from_case(&case).unwrap().unwrap();
        let shown = panels_over(&reference, &[Frame::default()]).unwrap();
        assert!(shown.panels.is_empty());
        assert_eq!(shown.rows(), 0);
        assert!(panels_over(&reference, &[]).is_none());
    }

    #[test]
    fn the_shock_tube_has_four_profiles_of_every_particle() {
        let case = preset("sod_1d");
        let reference = CaseReference::from_case(&case).unwrap().unwrap();
        let mut frame = row(0.1, 0.5, 0.0);
        frame.x.to_mut().iter_mut().for_each(|x| x[0] -= 0.25);
        let shown = panels_over(&reference, &[frame.clone()]).unwrap();
        let titles: Vec<&str> = shown.panels.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(
            titles,
            [
                "Density ρ along x at t = 0.1",
                "Velocity v along x at t = 0.1",
                "Pressure P along x at t = 0.1",
                "Specific internal energy u along x at t = 0.1"
            ]
        );
        for panel in &shown.panels {
            assert!(panel.x_tight);
            assert_eq!(series(panel, "particles").points.len(), frame.x.len());
            assert_eq!(series(panel, "exact (Riemann)").points.len(), 2000);
        }
        let norms: Vec<(&str, f64)> = shown.norms.iter().map(|n| (n.name, n.value)).collect();
        assert_eq!(norms, reference.errors(&frame).unwrap().errors);
    }
}
