//! The error norms of a run against the reference its case declares, by name, the primary one
//! first: what `sph run` prints and `sph study` compares.

use sph_engine::reference::channel_flow::{ChannelDrive, ChannelFlow};
use sph_engine::reference::dam_break::DamBreak;
use sph_engine::reference::{Hydrostatic, Noh, Sedov, SedovSolution, TaylorGreen};
use sph_engine::Frame;
use sph_proto as proto;

use crate::scene::reference_from_case;

/// Named error norms of a frame; `errors[0]` is the primary one.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceReport {
    pub reference: &'static str,
    pub errors: Vec<(&'static str, f64)>,
}

fn fluid_extent(case: &proto::Case, axis: usize) -> Option<(f64, f64)> {
    let fluid = case
        .blocks
        .iter()
        .filter(|b| b.kind == proto::BlockKind::Fluid);
    let (lo, hi) = fluid.fold((f64::MAX, f64::MIN), |(l, h), b| {
        (l.min(b.min[axis]), h.max(b.max[axis]))
    });
    (lo < hi).then_some((lo, hi))
}

/// The errors of `frame` (the final one) against `case`'s reference, if it declares one.
pub fn reference_errors(case: &proto::Case, frame: &Frame) -> Option<ReferenceReport> {
    match case.reference.as_ref()? {
        proto::Reference::ShockTube { .. } => {
            let e = reference_from_case(case).ok().flatten()?.errors(frame);
            Some(ReferenceReport {
                reference: "shock_tube",
                errors: vec![
                    ("l1_density", e.l1_density),
                    ("l1_velocity", e.l1_velocity),
                    ("l1_pressure", e.l1_pressure),
                    ("l1_internal_energy", e.l1_internal_energy),
                    ("linf_density", e.linf_density),
                ],
            })
        }
        proto::Reference::Hydrostatic { surface, axis } => {
            let proto::Eos::Tait { rho0, .. } = case.physics.eos else {
                return None;
            };
            let g = case
                .physics
                .gravity
                .as_ref()?
                .iter()
                .map(|c| c * c)
                .sum::<f64>()
                .sqrt();
            let (bottom, _) = fluid_extent(case, *axis)?;
            let e = Hydrostatic {
                rho0,
                g,
                surface: *surface,
                bottom,
                axis: *axis,
            }
            .errors(frame, 10);
            Some(ReferenceReport {
                reference: "hydrostatic",
                errors: vec![
                    ("pressure_profile", e.profile),
                    ("max_speed_over_sqrt_gh", e.max_speed),
                ],
            })
        }
        r @ (proto::Reference::Poiseuille { .. } | proto::Reference::Couette { .. }) => {
            let (drive, width, axis, name) = match *r {
                proto::Reference::Poiseuille {
                    body_force,
                    width,
                    axis,
                } => (
                    ChannelDrive::Poiseuille { body_force },
                    width,
                    axis,
                    "poiseuille",
                ),
                proto::Reference::Couette {
                    wall_velocity,
                    width,
                    axis,
                } => (
                    ChannelDrive::Couette { wall_velocity },
                    width,
                    axis,
                    "couette",
                ),
                _ => return None,
            };
            let proto::PhysicalViscosity::Morris1997 { nu } = case.physics.physical_viscosity
            else {
                return None;
            };
            let (lower_plate, _) = fluid_extent(case, axis)?;
            let flow_axis = usize::from(axis == 0);
            let channel = ChannelFlow {
                drive,
                nu,
                width,
                lower_plate,
                axis,
                flow_axis,
            };
            let slabs = (width
                / case
                    .blocks
                    .iter()
                    .find(|b| b.kind == proto::BlockKind::Fluid)?
                    .spacing)
                .round() as usize;
            let e = channel.errors(frame, slabs.max(1));
            Some(ReferenceReport {
                reference: name,
                errors: vec![
                    ("profile_max_over_peak", e.max),
                    ("profile_rms_over_peak", e.rms),
                ],
            })
        }
        proto::Reference::DamBreak {
            column_width,
            column_height,
        } => {
            let g = case.physics.gravity.as_ref()?;
            let up_axis = 1;
            let dam = DamBreak {
                column_width: *column_width,
                column_height: *column_height,
                g: -g[up_axis],
                wall: case.domain.min[0],
                floor: case.domain.min[up_axis],
                flow_axis: 0,
                up_axis,
                spacing: case
                    .blocks
                    .iter()
                    .find(|b| b.kind == proto::BlockKind::Fluid)?
                    .spacing,
            };
            let s = dam.sample(frame)?;
            let mut errors = vec![(
                "front_relative_error",
                s.relative_error().unwrap_or(f64::NAN),
            )];
            errors.push(("front_z_over_a", s.z_over_a));
            errors.push(("t_star", s.t_star));
            Some(ReferenceReport {
                reference: "dam_break",
                errors,
            })
        }
        proto::Reference::Sedov {
            energy,
            density,
            centre,
        } => {
            let proto::Eos::IdealGas { gamma } = case.physics.eos else {
                return None;
            };
            let sedov = Sedov {
                solution: SedovSolution::new(gamma, case.dimension).ok()?,
                energy: *energy,
                rho0: *density,
                centre: padded(centre),
            };
            // Shells half the finest spacing wide: the peak is located to ±¼ spacing.
            let e = sedov.errors(frame, 0.5 * finest_spacing(case)?);
            Some(ReferenceReport {
                reference: "sedov",
                errors: vec![
                    ("shock_radius_relative_error", e.shock_radius_error),
                    ("l1_density", e.l1_density),
                    ("shock_radius", e.shock_radius),
                    ("exact_shock_radius", e.exact_shock_radius),
                ],
            })
        }
        proto::Reference::Noh {
            speed,
            density,
            centre,
        } => {
            let proto::Eos::IdealGas { gamma } = case.physics.eos else {
                return None;
            };
            let e = Noh {
                gamma,
                dimension: case.dimension,
                speed: *speed,
                rho0: *density,
                centre: padded(centre),
            }
            .errors(frame);
            Some(ReferenceReport {
                reference: "noh",
                errors: vec![
                    ("plateau_relative_error", e.plateau_error),
                    ("l1_density", e.l1_density),
                    ("plateau_density", e.plateau_density),
                    ("central_density_deficit", e.central_deficit),
                ],
            })
        }
        proto::Reference::TaylorGreen { u0, reynolds } => {
            let e = TaylorGreen {
                u0: *u0,
                reynolds: *reynolds,
                period: case.domain.max[0] - case.domain.min[0],
                origin: [case.domain.min[0], case.domain.min[1]],
            }
            .errors(frame);
            Some(ReferenceReport {
                reference: "taylor_green",
                errors: vec![
                    ("max_speed_relative_error", e.max_speed),
                    ("l1_velocity_over_max", e.l1_velocity),
                ],
            })
        }
        _ => None,
    }
}

fn padded(x: &[f64]) -> [f64; 3] {
    let mut p = [0.0; 3];
    p[..x.len()].copy_from_slice(x);
    p
}

fn finest_spacing(case: &proto::Case) -> Option<f64> {
    case.blocks
        .iter()
        .filter(|b| b.kind == proto::BlockKind::Fluid)
        .map(|b| b.spacing)
        .min_by(f64::total_cmp)
}
