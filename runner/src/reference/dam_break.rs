//! The dam break: the surge front of the final frame against Martin & Moyce's (1952) data.

use sph_engine::reference::dam_break::DamBreak;
use sph_engine::Frame;
use sph_proto as proto;

use super::{fluid_spacing, Norms, Reference};

impl Reference for DamBreak {
    type Spec = proto::DamBreakSpec;

    /// The column stands against the domain's low-x wall on its floor, gravity along −y.
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        let up_axis = 1;
        let (Some(g), Some(spacing)) = (case.physics.gravity.as_ref(), fluid_spacing(case)) else {
            return Ok(None);
        };
        Ok(Some(DamBreak {
            column_width: spec.column_width,
            column_height: spec.column_height,
            g: -g[up_axis],
            wall: case.domain.min[0],
            floor: case.domain.min[up_axis],
            flow_axis: 0,
            up_axis,
            spacing,
        }))
    }

    fn name(&self) -> &'static str {
        "dam_break"
    }

    /// `None` without fluid on the floor.
    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let s = self.sample(frame)?;
        Some(vec![
            (
                "front_relative_error",
                s.relative_error().unwrap_or(f64::NAN),
            ),
            ("front_z_over_a", s.z_over_a),
            ("t_star", s.t_star),
        ])
    }
}
