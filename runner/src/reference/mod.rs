//! The reference a case declares, built from the case ([`case_reference`]), and the error norms
//! of a run against it, by name, the primary one first ([`reference_errors`]): what `sph run`
//! prints, `sph study` compares and `sph plot` draws.

use sph_engine::reference::channel_flow::{ChannelDrive, ChannelFlow};
use sph_engine::reference::dam_break::DamBreak;
use sph_engine::reference::ghia::LidDrivenCavity;
use sph_engine::reference::{
    Hydrostatic, KelvinHelmholtz, Noh, Sedov, SedovSolution, ShearLayers, ShockTube, TaylorGreen,
};
use sph_engine::Frame;
use sph_proto as proto;

use crate::scene::reference_from_case;

/// Slabs from the bottom to the surface in which the hydrostatic profile is averaged.
pub const HYDROSTATIC_SLABS: usize = 10;

/// Named error norms of a frame; `errors[0]` is the primary one.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceReport {
    pub reference: &'static str,
    pub errors: Vec<(&'static str, f64)>,
}

/// A case's reference with the geometry it is measured in.
#[derive(Debug, Clone)]
pub enum CaseReference {
    ShockTube(ShockTube),
    /// The column, and the slabs the profile is averaged in.
    Hydrostatic {
        column: Hydrostatic,
        slabs: usize,
    },
    /// Poiseuille or Couette (`name`), and the slabs across the channel (one per lattice row).
    ChannelFlow {
        name: &'static str,
        channel: ChannelFlow,
        slabs: usize,
    },
    DamBreak(DamBreak),
    TaylorGreen(TaylorGreen),
    LidDrivenCavity(LidDrivenCavity),
    /// The explosion, and the width of the shells the density is binned in.
    Sedov {
        blast: Sedov,
        shell: f64,
    },
    Noh(Noh),
    /// Judged on the history of the seeded mode's amplitude, not on the final frame alone.
    KelvinHelmholtz(KelvinHelmholtz),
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

fn fluid_spacing(case: &proto::Case) -> Option<f64> {
    case.blocks
        .iter()
        .find(|b| b.kind == proto::BlockKind::Fluid)
        .map(|b| b.spacing)
}

/// The reference `case` declares, in the geometry of its fluid; `None` when it declares none
/// or the case lacks what the reference needs (a Tait EOS for the hydrostatic tank, a Morris
/// viscosity for the channel flows, gravity for the liquids under it, a fluid block).
pub fn case_reference(case: &proto::Case) -> Option<CaseReference> {
    let g = || {
        case.physics
            .gravity
            .as_ref()
            .map(|g| g.iter().map(|c| c * c).sum::<f64>().sqrt())
    };
    match case.reference.as_ref()? {
        proto::Reference::ShockTube { .. } => reference_from_case(case)
            .ok()
            .flatten()
            .map(CaseReference::ShockTube),
        proto::Reference::Hydrostatic { surface, axis } => {
            let proto::Eos::Tait { rho0, .. } = case.physics.eos else {
                return None;
            };
            let (bottom, _) = fluid_extent(case, *axis)?;
            Some(CaseReference::Hydrostatic {
                column: Hydrostatic {
                    rho0,
                    g: g()?,
                    surface: *surface,
                    bottom,
                    axis: *axis,
                },
                slabs: HYDROSTATIC_SLABS,
            })
        }
        &proto::Reference::Poiseuille {
            body_force,
            width,
            axis,
        } => channel(
            case,
            "poiseuille",
            ChannelDrive::Poiseuille { body_force },
            width,
            axis,
        ),
        &proto::Reference::Couette {
            wall_velocity,
            width,
            axis,
        } => channel(
            case,
            "couette",
            ChannelDrive::Couette { wall_velocity },
            width,
            axis,
        ),
        &proto::Reference::DamBreak {
            column_width,
            column_height,
        } => {
            let up_axis = 1;
            Some(CaseReference::DamBreak(DamBreak {
                column_width,
                column_height,
                g: -case.physics.gravity.as_ref()?[up_axis],
                wall: case.domain.min[0],
                floor: case.domain.min[up_axis],
                flow_axis: 0,
                up_axis,
                spacing: fluid_spacing(case)?,
            }))
        }
        &proto::Reference::TaylorGreen { u0, reynolds } => {
            Some(CaseReference::TaylorGreen(TaylorGreen {
                u0,
                reynolds,
                period: case.domain.max[0] - case.domain.min[0],
                origin: [case.domain.min[0], case.domain.min[1]],
            }))
        }
        &proto::Reference::LidDrivenCavity {
            reynolds,
            lid_velocity,
        } => {
            let (x0, x1) = fluid_extent(case, 0)?;
            let (y0, _) = fluid_extent(case, 1)?;
            Some(CaseReference::LidDrivenCavity(LidDrivenCavity {
                reynolds,
                lid_velocity,
                min: [x0, y0],
                side: x1 - x0,
                spacing: fluid_spacing(case)?,
            }))
        }
        proto::Reference::Sedov {
            energy,
            density,
            centre,
        } => {
            let proto::Eos::IdealGas { gamma } = case.physics.eos else {
                return None;
            };
            Some(CaseReference::Sedov {
                blast: Sedov {
                    solution: SedovSolution::new(gamma, case.dimension).ok()?,
                    energy: *energy,
                    rho0: *density,
                    centre: padded(centre),
                },
                // Half the finest spacing: the peak is located to ±¼ spacing.
                shell: 0.5 * finest_spacing(case)?,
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
            Some(CaseReference::Noh(Noh {
                gamma,
                dimension: case.dimension,
                speed: *speed,
                rho0: *density,
                centre: padded(centre),
            }))
        }
        &proto::Reference::KelvinHelmholtz { linear_phase } => {
            let proto::Eos::IdealGas { gamma } = case.physics.eos else {
                return None;
            };
            let (block, field) = case.blocks.iter().find_map(|b| match b.velocity_field {
                Some(f @ proto::VelocityField::ShearLayers { .. }) => Some((b, f)),
                _ => None,
            })?;
            let proto::VelocityField::ShearLayers {
                speed_difference,
                thickness,
                seed_amplitude,
                seed_modes,
            } = field
            else {
                return None;
            };
            // The streams share one density and pressure (the block's), so one sound speed.
            let p = match block.initial {
                proto::Thermo::Pressure(p) => p,
                proto::Thermo::InternalEnergy(u) => (gamma - 1.0) * block.density * u,
                proto::Thermo::FromDensity => return None,
            };
            Some(CaseReference::KelvinHelmholtz(KelvinHelmholtz {
                layers: ShearLayers {
                    speed_difference,
                    thickness,
                    seed_amplitude,
                    seed_modes,
                    origin: [block.min[0], block.min[1]],
                    size: [block.max[0] - block.min[0], block.max[1] - block.min[1]],
                },
                sound_speed: (gamma * p / block.density).sqrt(),
                linear_phase,
            }))
        }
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

fn channel(
    case: &proto::Case,
    name: &'static str,
    drive: ChannelDrive,
    width: f64,
    axis: usize,
) -> Option<CaseReference> {
    let proto::PhysicalViscosity::Morris1997 { nu } = case.physics.physical_viscosity else {
        return None;
    };
    let (lower_plate, _) = fluid_extent(case, axis)?;
    let slabs = (width / fluid_spacing(case)?).round() as usize;
    Some(CaseReference::ChannelFlow {
        name,
        channel: ChannelFlow {
            drive,
            nu,
            width,
            lower_plate,
            axis,
            flow_axis: usize::from(axis == 0),
        },
        slabs: slabs.max(1),
    })
}

impl CaseReference {
    /// The reference's name, as a case declares it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ShockTube(_) => "shock_tube",
            Self::Hydrostatic { .. } => "hydrostatic",
            Self::ChannelFlow { name, .. } => name,
            Self::DamBreak(_) => "dam_break",
            Self::TaylorGreen(_) => "taylor_green",
            Self::LidDrivenCavity(_) => "lid_driven_cavity",
            Self::Sedov { .. } => "sedov",
            Self::Noh(_) => "noh",
            Self::KelvinHelmholtz(_) => "kelvin_helmholtz",
        }
    }

    /// What this reference measures on every output frame when it judges a run by its history
    /// (the Kelvin–Helmholtz mode amplitude; the Taylor–Green largest-speed error, whose bar
    /// holds over the whole run); `None` for references judged on the final frame alone.
    pub fn sample(&self, frame: &Frame) -> Option<f64> {
        match self {
            Self::KelvinHelmholtz(kh) => Some(kh.mode_amplitude(frame)),
            Self::TaylorGreen(tg) => Some(tg.errors(frame).max_speed),
            _ => None,
        }
    }

    /// The errors of a run from its final frame and the `(t, sample)` history of its output
    /// frames ([`CaseReference::sample`]); `None` when it cannot be measured.
    pub fn errors_of_run(&self, frame: &Frame, history: &[(f64, f64)]) -> Option<ReferenceReport> {
        match self {
            Self::KelvinHelmholtz(kh) => {
                let e = kh.errors(history)?;
                Some(ReferenceReport {
                    reference: self.name(),
                    errors: vec![
                        ("growth_rate_relative_error", e.growth_rate_error),
                        ("measured_growth_rate", e.measured_rate),
                        ("linear_growth_rate", e.linear_rate),
                        ("final_mode_amplitude", kh.mode_amplitude(frame)),
                    ],
                })
            }
            Self::TaylorGreen(_) => {
                // The signed error of largest magnitude over the output frames, then the final
                // frame's norms.
                let worst = history.iter().map(|&(_, e)| e).fold(0.0, |w: f64, e| {
                    if e.abs() > w.abs() {
                        e
                    } else {
                        w
                    }
                });
                let mut report = self.errors(frame)?;
                report
                    .errors
                    .insert(0, ("worst_max_speed_relative_error", worst));
                Some(report)
            }
            _ => self.errors(frame),
        }
    }

    /// The errors of `frame` (the final one) against the reference; `None` when the frame
    /// cannot be measured (a dam break without fluid on the floor, a cavity without a table at
    /// its Reynolds number, a reference judged on the history: [`CaseReference::errors_of_run`]).
    pub fn errors(&self, frame: &Frame) -> Option<ReferenceReport> {
        let errors = match self {
            Self::ShockTube(tube) => {
                let e = tube.errors(frame);
                vec![
                    ("l1_density", e.l1_density),
                    ("l1_velocity", e.l1_velocity),
                    ("l1_pressure", e.l1_pressure),
                    ("l1_internal_energy", e.l1_internal_energy),
                    ("linf_density", e.linf_density),
                ]
            }
            Self::Hydrostatic { column, slabs } => {
                let e = column.errors(frame, *slabs);
                vec![
                    ("pressure_profile", e.profile),
                    ("max_speed_over_sqrt_gh", e.max_speed),
                ]
            }
            Self::ChannelFlow { channel, slabs, .. } => {
                let e = channel.errors(frame, *slabs);
                vec![
                    ("profile_max_over_peak", e.max),
                    ("profile_rms_over_peak", e.rms),
                ]
            }
            Self::DamBreak(dam) => {
                let s = dam.sample(frame)?;
                vec![
                    (
                        "front_relative_error",
                        s.relative_error().unwrap_or(f64::NAN),
                    ),
                    ("front_z_over_a", s.z_over_a),
                    ("t_star", s.t_star),
                ]
            }
            Self::TaylorGreen(tg) => {
                let e = tg.errors(frame);
                vec![
                    ("max_speed_relative_error", e.max_speed),
                    ("l1_velocity_over_max", e.l1_velocity),
                ]
            }
            Self::LidDrivenCavity(cavity) => {
                vec![("centre_line_u_max_error", cavity.max_error(frame)?)]
            }
            Self::Sedov { blast, shell } => {
                // L1(ρ) first: a norm of the whole profile, unlike the shock radius, which is
                // quantised to ±¼ spacing by the shells and so cannot show a convergence order.
                let e = blast.errors(frame, *shell);
                vec![
                    ("l1_density", e.l1_density),
                    ("shock_radius_relative_error", e.shock_radius_error),
                    ("l1_velocity", e.l1_velocity),
                    ("l1_pressure", e.l1_pressure),
                    ("linf_density", e.linf_density),
                    ("shock_radius", e.shock_radius),
                    ("exact_shock_radius", e.exact_shock_radius),
                ]
            }
            Self::KelvinHelmholtz(_) => return None,
            Self::Noh(noh) => {
                let e = noh.errors(frame);
                vec![
                    ("plateau_relative_error", e.plateau_error),
                    ("l1_density", e.l1_density),
                    ("plateau_density", e.plateau_density),
                    ("central_density_deficit", e.central_deficit),
                ]
            }
        };
        Some(ReferenceReport {
            reference: self.name(),
            errors,
        })
    }
}

/// The errors of `frame` (the final one) against `case`'s reference, if it declares one.
pub fn reference_errors(case: &proto::Case, frame: &Frame) -> Option<ReferenceReport> {
    case_reference(case)?.errors(frame)
}

/// The errors of a run's output `frames` (in time order) against `case`'s reference.
pub fn reference_errors_over(case: &proto::Case, frames: &[Frame]) -> Option<ReferenceReport> {
    let mut run = RunReference::new(case);
    frames.iter().for_each(|f| run.observe(f));
    run.report(frames.last()?)
}

/// A case's reference following a run: samples every output frame, reports at the end.
#[derive(Debug, Clone)]
pub struct RunReference {
    reference: Option<CaseReference>,
    history: Vec<(f64, f64)>,
}

impl RunReference {
    pub fn new(case: &proto::Case) -> Self {
        Self {
            reference: case_reference(case),
            history: Vec::new(),
        }
    }

    /// Takes an output frame.
    pub fn observe(&mut self, frame: &Frame) {
        if let Some(s) = self.reference.as_ref().and_then(|r| r.sample(frame)) {
            self.history.push((frame.t, s));
        }
    }

    /// The `(t, sample)` history so far.
    pub fn history(&self) -> &[(f64, f64)] {
        &self.history
    }

    /// The errors of the run whose final frame is `frame`.
    pub fn report(&self, frame: &Frame) -> Option<ReferenceReport> {
        self.reference.as_ref()?.errors_of_run(frame, &self.history)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset(name: &str) -> proto::Case {
        let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let json = std::fs::read_to_string(&path).expect("preset");
        proto::parse_case(&json, &Default::default()).expect("valid preset")
    }

    #[test]
    fn sedov_reports_the_profile_norms_with_l1_density_first() {
        let case = preset("extreme/sedov_2d");
        let Some(CaseReference::Sedov { blast, shell }) = case_reference(&case) else {
            panic!("sedov_2d declares a sedov reference");
        };
        assert_eq!(shell, 0.005, "half the preset's spacing");
        // The preset's lattice at t = 0.1 carrying the exact profile: every norm vanishes.
        let t = 0.1;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..100 {
            for j in 0..100 {
                let x = [-0.495 + 0.01 * i as f64, -0.495 + 0.01 * j as f64, 0.0];
                let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                let vr = blast.radial_speed(r, t);
                frame.x.push(x);
                frame.v.push([vr * x[0] / r, vr * x[1] / r, 0.0]);
                frame.rho.push(blast.density(r, t));
                frame.p.push(blast.pressure(r, t));
            }
        }
        let report = reference_errors(&case, &frame).expect("measurable");
        let names: Vec<&str> = report.errors.iter().map(|e| e.0).collect();
        assert_eq!(
            names,
            [
                "l1_density",
                "shock_radius_relative_error",
                "l1_velocity",
                "l1_pressure",
                "linf_density",
                "shock_radius",
                "exact_shock_radius"
            ]
        );
        for (name, e) in &report.errors[..5] {
            // The radius is read off shells half a spacing wide: ±¼ spacing of 0.365.
            let bar = if *name == "shock_radius_relative_error" {
                0.0025 / 0.36
            } else {
                1e-12
            };
            assert!(e.abs() <= bar, "{name} = {e}");
        }
    }
}
