//! The lid-driven cavity: u on the vertical centre line of the final frame against Ghia et al.
//! (1982).

use sph_engine::reference::ghia::LidDrivenCavity;
use sph_engine::Frame;
use sph_proto as proto;

use super::{fluid_extent, fluid_spacing, Norms, Reference};

impl Reference for LidDrivenCavity {
    type Spec = proto::LidDrivenCavitySpec;

    /// The cavity is the fluid's square (its low corner and x extent).
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        let (Some((x0, x1)), Some((y0, _)), Some(spacing)) = (
            fluid_extent(case, 0),
            fluid_extent(case, 1),
            fluid_spacing(case),
        ) else {
            return Ok(None);
        };
        Ok(Some(LidDrivenCavity {
            reynolds: spec.reynolds,
            lid_velocity: spec.lid_velocity,
            min: [x0, y0],
            side: x1 - x0,
            spacing,
        }))
    }

    fn name(&self) -> &'static str {
        "lid_driven_cavity"
    }

    /// `None` without a table at the cavity's Reynolds number.
    fn norms(&self, frame: &Frame) -> Option<Norms> {
        Some(vec![("centre_line_u_max_error", self.max_error(frame)?)])
    }
}
