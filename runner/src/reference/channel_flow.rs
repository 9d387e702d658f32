//! Plane Poiseuille and Couette flow: the velocity profile across the channel of the final
//! frame, averaged in slabs one lattice row thick, against the series solution.

use sph_engine::reference::channel_flow::{ChannelDrive, ChannelFlow};
use sph_engine::Frame;
use sph_proto as proto;

use super::{fluid_extent, fluid_spacing, Norms, Reference};

/// A channel flow as a case declares it: Poiseuille or Couette (`name`), by what drives it.
#[derive(Debug, Clone, Copy)]
pub struct ChannelSpec {
    pub name: &'static str,
    pub drive: ChannelDrive,
    /// Plate distance.
    pub width: f64,
    /// The axis across the channel.
    pub axis: usize,
}

impl From<&proto::PoiseuilleSpec> for ChannelSpec {
    fn from(s: &proto::PoiseuilleSpec) -> Self {
        ChannelSpec {
            name: "poiseuille",
            drive: ChannelDrive::Poiseuille {
                body_force: s.body_force,
            },
            width: s.width,
            axis: s.axis,
        }
    }
}

impl From<&proto::CouetteSpec> for ChannelSpec {
    fn from(s: &proto::CouetteSpec) -> Self {
        ChannelSpec {
            name: "couette",
            drive: ChannelDrive::Couette {
                wall_velocity: s.wall_velocity,
            },
            width: s.width,
            axis: s.axis,
        }
    }
}

/// The channel, its name, and the slabs across it (one per lattice row).
#[derive(Debug, Clone)]
pub struct ChannelSlabs {
    pub name: &'static str,
    pub channel: ChannelFlow,
    pub slabs: usize,
}

impl Reference for ChannelSlabs {
    type Spec = ChannelSpec;

    /// Needs Morris's viscosity (its ν) and a fluid block (the lower plate, the rows).
    fn from_case(case: &proto::Case, spec: &ChannelSpec) -> Result<Option<Self>, String> {
        let proto::PhysicalViscositySpec::Morris1997 { nu } = case.physics.physical_viscosity
        else {
            return Ok(None);
        };
        let (Some((lower_plate, _)), Some(spacing)) =
            (fluid_extent(case, spec.axis), fluid_spacing(case))
        else {
            return Ok(None);
        };
        let slabs = (spec.width / spacing).round() as usize;
        Ok(Some(ChannelSlabs {
            name: spec.name,
            channel: ChannelFlow {
                drive: spec.drive,
                nu,
                width: spec.width,
                lower_plate,
                axis: spec.axis,
                flow_axis: usize::from(spec.axis == 0),
            },
            slabs: slabs.max(1),
        }))
    }

    fn name(&self) -> &'static str {
        self.name
    }

    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.channel.errors(frame, self.slabs);
        Some(vec![
            ("profile_max_over_peak", e.max),
            ("profile_rms_over_peak", e.rms),
        ])
    }
}
