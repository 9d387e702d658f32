//! The hydrostatic tank: the pressure profile of the final frame, averaged in slabs from the
//! bottom to the surface, against `ρ0 |g| (H − z)`, and the largest speed.

use sph_engine::reference::Hydrostatic;
use sph_engine::Frame;
use sph_proto as proto;

use super::{fluid_extent, gravity, Norms, Reference};

/// Slabs from the bottom to the surface in which the hydrostatic profile is averaged.
pub const HYDROSTATIC_SLABS: usize = 10;

/// The column at rest, and the slabs its profile is averaged in.
#[derive(Debug, Clone)]
pub struct HydrostaticSlabs {
    pub column: Hydrostatic,
    pub slabs: usize,
}

impl Reference for HydrostaticSlabs {
    type Spec = proto::HydrostaticSpec;

    /// Needs the Tait EOS (its ρ0), gravity and a fluid block (the bottom of the column).
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        let proto::EosSpec::Tait { rho0, .. } = case.physics.eos else {
            return Ok(None);
        };
        let Some((bottom, _)) = fluid_extent(case, spec.axis) else {
            return Ok(None);
        };
        Ok(gravity(case).map(|g| HydrostaticSlabs {
            column: Hydrostatic {
                rho0,
                g,
                surface: spec.surface,
                bottom,
                axis: spec.axis,
            },
            slabs: HYDROSTATIC_SLABS,
        }))
    }

    fn name(&self) -> &'static str {
        "hydrostatic"
    }

    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.column.errors(frame, self.slabs);
        Some(vec![
            ("pressure_profile", e.profile),
            ("max_speed_over_sqrt_gh", e.max_speed),
        ])
    }
}
