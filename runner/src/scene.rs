//! Maps a validated case (`sph-proto`) onto the engine's scene. This and the reference rooms
//! (`reference/`, the case's exact solution) are the only places that know both vocabularies.

use sph_engine::physics::{
    Cleary1998, Eos, IdealGas, Monaghan1992, Monaghan1997, Morris1997, MorrisMonaghan1997,
    Price2008, Price2008Switch, Tait, TransportVelocity, Viscosity, WallSlip,
};
use sph_engine::scene::{BlockKind, EnergyInjection, LatticeBlock, RadialVelocity, VelocityField};
use sph_engine::{
    Boundary, DensityMethod, InitialThermo, Integrator, Kernel, Scene, SmoothingLength, TimeControl,
};
use sph_proto as proto;

/// The engine scene of a case.
pub fn scene_from_case(case: &proto::Case) -> Scene {
    let blocks = case
        .blocks
        .iter()
        .map(|b| LatticeBlock {
            min: b.min.clone(),
            counts: b.counts.clone(),
            spacing: b.spacing,
            density: b.density,
            thermo: match b.initial {
                proto::Thermo::Pressure(p) => InitialThermo::Pressure(p),
                proto::Thermo::InternalEnergy(u) => InitialThermo::InternalEnergy(u),
                proto::Thermo::FromDensity => InitialThermo::Density,
            },
            velocity: b.velocity.clone(),
            kind: match b.kind {
                proto::BlockKind::Fluid => BlockKind::Fluid,
                proto::BlockKind::Wall => BlockKind::Wall,
            },
            hydrostatic: b.hydrostatic,
            energy_injection: b.energy_injection.as_ref().map(|e| EnergyInjection {
                centre: e.centre.clone(),
                radius: e.radius,
                energy: e.energy,
            }),
            radial_velocity: b.radial_velocity.as_ref().map(|r| RadialVelocity {
                centre: r.centre.clone(),
                speed: r.speed,
            }),
            velocity_field: b.velocity_field.map(|f| match f {
                proto::VelocityField::TaylorGreen { amplitude } => {
                    VelocityField::TaylorGreen { amplitude }
                }
                proto::VelocityField::ShearLayers {
                    speed_difference,
                    thickness,
                    seed_amplitude,
                    seed_modes,
                } => VelocityField::ShearLayers {
                    speed_difference,
                    thickness,
                    seed_amplitude,
                    seed_modes,
                },
            }),
            jitter: b.jitter,
        })
        .collect();
    let sph = &case.sph;
    let transport_velocity = sph.shifting == proto::Shifting::TransportVelocity;
    let eos = match case.physics.eos {
        proto::Eos::IdealGas { gamma } => Eos::IdealGas(IdealGas { gamma }),
        proto::Eos::Tait {
            rho0,
            gamma,
            background_pressure,
            ..
        } => Eos::Tait(Tait {
            rho0,
            // Validation resolved c0 (given, or 10 × the expected maximum speed).
            c0: case.sound_speed().unwrap_or(f64::NAN),
            gamma,
            // With the transport velocity the background pressure drives only the transport
            // correction (Adami et al. 2013), not the momentum equation.
            background_pressure: if transport_velocity {
                0.0
            } else {
                background_pressure
            },
        }),
    };
    Scene {
        dimension: case.dimension,
        domain_min: case.domain.min.clone(),
        domain_max: case.domain.max.clone(),
        boundaries: case
            .domain
            .boundaries
            .iter()
            .map(|b| match b {
                proto::Boundary::Periodic => Boundary::Periodic,
                proto::Boundary::Wall => Boundary::Wall,
                proto::Boundary::Solid => Boundary::Solid,
                proto::Boundary::None => Boundary::None,
            })
            .collect(),
        blocks,
        kernel: match sph.kernel {
            proto::Kernel::CubicSpline => Kernel::CubicSpline,
            proto::Kernel::QuinticSpline => Kernel::QuinticSpline,
            proto::Kernel::WendlandC2 => Kernel::WendlandC2,
            proto::Kernel::WendlandC4 => Kernel::WendlandC4,
        },
        eta: sph.eta,
        smoothing: if sph.adaptive_h {
            SmoothingLength::Adaptive {
                tolerance: sph.h_tolerance,
            }
        } else {
            SmoothingLength::Fixed
        },
        density: match sph.density {
            proto::DensityMethod::Summation => DensityMethod::Summation {
                shepard: sph.shepard,
            },
            proto::DensityMethod::Continuity => DensityMethod::Continuity,
        },
        integrator: match sph.integrator {
            proto::Integrator::VerletDkd => Integrator::VerletDkd,
            proto::Integrator::LeapfrogKdk => Integrator::LeapfrogKdk,
        },
        time: TimeControl {
            end: case.time.end,
            cfl: case.time.cfl,
            acceleration_factor: case.time.acceleration_factor,
            fixed_dt: case.time.fixed_dt,
            dt_min: case.time.dt_min,
            max_steps: case.time.max_steps,
        },
        eos,
        viscosity: match case.physics.viscosity {
            proto::Viscosity::None => None,
            proto::Viscosity::Monaghan1992 {
                alpha,
                beta,
                epsilon,
            } => Some(Viscosity::Monaghan1992(Monaghan1992 {
                alpha,
                beta,
                epsilon,
            })),
            proto::Viscosity::Cleary1998 { alpha, epsilon } => {
                Some(Viscosity::Cleary1998(Cleary1998 { alpha, epsilon }))
            }
            proto::Viscosity::Monaghan1997 { alpha, beta } => {
                Some(Viscosity::Monaghan1997(Monaghan1997 { alpha, beta }))
            }
        },
        viscosity_switch: match (case.physics.viscosity_switch, case.physics.viscosity) {
            (
                proto::ViscositySwitch::MorrisMonaghan1997 { alpha_min, decay },
                proto::Viscosity::Monaghan1992 { alpha, .. }
                | proto::Viscosity::Monaghan1997 { alpha, .. },
            ) => Some(MorrisMonaghan1997 {
                alpha_min,
                alpha_max: alpha,
                decay,
            }),
            _ => None,
        },
        conductivity: match case.physics.conductivity {
            proto::Conductivity::None => None,
            proto::Conductivity::Price2008 { alpha_u } => Some(Price2008 { alpha_u }),
        },
        conductivity_switch: match (case.physics.conductivity_switch, case.physics.conductivity) {
            (
                proto::ConductivitySwitch::Price2008 { alpha_u_min, decay },
                proto::Conductivity::Price2008 { alpha_u },
            ) => Some(Price2008Switch {
                alpha_min: alpha_u_min,
                alpha_max: alpha_u,
                decay,
            }),
            _ => None,
        },
        gravity: case.physics.gravity.clone(),
        physical_viscosity: match case.physics.physical_viscosity {
            proto::PhysicalViscosity::None => None,
            proto::PhysicalViscosity::Morris1997 { nu } => Some(Morris1997 { nu }),
        },
        delta_sph: sph.delta_sph,
        wall_slip: match case.physics.wall_slip {
            proto::WallSlip::NoSlip => WallSlip::NoSlip,
            proto::WallSlip::FreeSlip => WallSlip::FreeSlip,
        },
        xsph: sph.xsph,
        shepard_every: sph.shepard_every,
        edac: match sph.pressure {
            proto::Pressure::EquationOfState => None,
            proto::Pressure::Edac { alpha } => Some(alpha),
        },
        transport: match (transport_velocity, case.physics.eos) {
            (
                true,
                proto::Eos::Tait {
                    background_pressure,
                    ..
                },
            ) => Some(TransportVelocity {
                background_pressure,
            }),
            _ => None,
        },
    }
}
