//! The Taylor–Green vortex: the velocity field against the exact decay. Its bar on the largest
//! speed holds over the whole run, so every output frame is sampled.

use sph_engine::reference::TaylorGreen;
use sph_engine::Frame;
use sph_proto as proto;

use super::{Norms, Reference};

impl Reference for TaylorGreen {
    type Spec = proto::TaylorGreenSpec;

    /// The vortex's period is the domain's width along x, its origin the domain's corner.
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        Ok(Some(TaylorGreen {
            u0: spec.u0,
            reynolds: spec.reynolds,
            period: case.domain.max[0] - case.domain.min[0],
            origin: [case.domain.min[0], case.domain.min[1]],
        }))
    }

    fn name(&self) -> &'static str {
        "taylor_green"
    }

    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.errors(frame);
        Some(vec![
            ("max_speed_relative_error", e.max_speed),
            ("l1_velocity_over_max", e.l1_velocity),
        ])
    }

    /// The largest-speed error of every output frame.
    fn history_sample(&self, frame: &Frame) -> Option<f64> {
        Some(self.errors(frame).max_speed)
    }

    /// The signed largest-speed error of largest magnitude over the output frames, then the
    /// final frame's norms.
    fn norms_of_run(&self, frame: &Frame, history: &[(f64, f64)]) -> Option<Norms> {
        let worst =
            history.iter().map(|&(_, e)| e).fold(
                0.0,
                |w: f64, e| {
                    if e.abs() > w.abs() {
                        e
                    } else {
                        w
                    }
                },
            );
        let mut norms = self.norms(frame)?;
        norms.insert(0, ("worst_max_speed_relative_error", worst));
        Some(norms)
    }
}
