//! Maps a validated case (`sph-proto`) onto the engine's scene: one small function per concept,
//! each from the case's type to the engine's. This and the reference rooms (`reference/`, the
//! case's exact solution) are the only places that know both vocabularies.

use sph_engine::physics::{
    Cleary1998, DeltaSph, Edac, Eos, Gravity, IdealGas, Monaghan1992, Monaghan1997, Morris1997,
    MorrisMonaghan1997, Price2008, Price2008Switch, Tait, Terms, TransportVelocity, Viscosity,
    WallSlip,
};
use sph_engine::scene::region::{Aabb, Cylinder, Polygon, Region, Sphere, TriangleMesh};
use sph_engine::scene::{BlockKind, EnergyInjection, LatticeBlock, RadialVelocity, VelocityField};
use sph_engine::wall_motion::{Motion, Rotation, Signal, Translation};
use sph_engine::{
    Boundary, DensityMethod, InitialThermo, Integrator, Kernel, Numerics, Precision, Scene,
    SmoothingLength, TimeControl,
};
use sph_proto as proto;
use std::sync::Arc;

/// The engine scene of a case.
pub fn scene_from_case(case: &proto::Case) -> Scene {
    Scene {
        dimension: case.dimension,
        domain_min: case.domain.min.clone(),
        domain_max: case.domain.max.clone(),
        boundaries: case
            .domain
            .boundaries
            .iter()
            .map(|&b| boundary(b))
            .collect(),
        blocks: case.blocks.iter().map(block).collect(),
        numerics: numerics(case),
        terms: terms(case),
    }
}

fn boundary(b: proto::BoundarySpec) -> Boundary {
    match b {
        proto::BoundarySpec::Periodic => Boundary::Periodic,
        proto::BoundarySpec::Wall => Boundary::Wall,
        proto::BoundarySpec::Solid => Boundary::Solid,
        proto::BoundarySpec::None => Boundary::None,
    }
}

/// A wall's motion: a sinusoidal translation shares its frequency and phase over the axes, a
/// table's positions are split by axis.
fn motion(m: &proto::MotionSpec) -> Motion {
    let translation = m.translation.as_ref().map(|t| Translation {
        axes: match t {
            proto::TranslationSpec::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude
                .iter()
                .map(|&a| Signal::Sine {
                    amplitude: a,
                    frequency: *frequency,
                    phase: *phase,
                })
                .collect(),
            proto::TranslationSpec::Table { times, positions } => (0..positions[0].len())
                .map(|k| Signal::Table {
                    times: times.clone(),
                    values: positions.iter().map(|x| x[k]).collect(),
                })
                .collect(),
        },
    });
    let rotation = m.rotation.as_ref().map(|r| Rotation {
        centre: r.centre.clone(),
        axis: r.axis.clone(),
        angle: match &r.angle {
            proto::AngleSpec::Sine {
                amplitude,
                frequency,
                phase,
            } => Signal::Sine {
                amplitude: *amplitude,
                frequency: *frequency,
                phase: *phase,
            },
            proto::AngleSpec::Table { times, angles } => Signal::Table {
                times: times.clone(),
                values: angles.clone(),
            },
        },
    });
    Motion {
        translation,
        rotation,
    }
}

fn block(b: &proto::Block) -> LatticeBlock {
    LatticeBlock {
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
            proto::BlockKindSpec::Fluid => BlockKind::Fluid,
            proto::BlockKindSpec::Wall => BlockKind::Wall,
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
        velocity_field: b.velocity_field.map(velocity_field),
        jitter: b.jitter,
        motion: b.motion.as_ref().map(motion),
        region: b.region.as_ref().map(region),
        layers: b.layers,
    }
}

fn region(r: &proto::Region) -> Region {
    match r {
        proto::Region::Box { min, max } => Region::Box(Aabb {
            min: min.clone(),
            max: max.clone(),
        }),
        proto::Region::Sphere { centre, radius } => Region::Sphere(Sphere {
            centre: centre.clone(),
            radius: *radius,
        }),
        proto::Region::Cylinder {
            centre,
            axis,
            radius,
            length,
        } => Region::Cylinder(Cylinder {
            centre: centre.clone(),
            axis: axis.clone(),
            radius: *radius,
            length: *length,
        }),
        proto::Region::Polygon { vertices } => Region::Polygon(Polygon {
            vertices: vertices.clone(),
        }),
        proto::Region::Mesh(mesh) => {
            Region::Mesh(Arc::new(TriangleMesh::new(mesh.triangles.clone())))
        }
        proto::Region::Union(parts) => Region::Union(parts.iter().map(region).collect()),
        proto::Region::Difference(parts) => Region::Difference(parts.iter().map(region).collect()),
    }
}

fn velocity_field(f: proto::VelocityFieldSpec) -> VelocityField {
    match f {
        proto::VelocityFieldSpec::TaylorGreen { amplitude } => {
            VelocityField::TaylorGreen { amplitude }
        }
        proto::VelocityFieldSpec::ShearLayers {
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
    }
}

fn numerics(case: &proto::Case) -> Numerics {
    let sph = &case.sph;
    Numerics {
        kernel: kernel(sph.kernel),
        eta: sph.eta,
        smoothing: match sph.smoothing_length {
            proto::SmoothingSpec::Adaptive => SmoothingLength::Adaptive {
                tolerance: sph.h_tolerance,
            },
            proto::SmoothingSpec::Fixed => SmoothingLength::Fixed,
        },
        density: match sph.density {
            proto::DensitySpec::Summation => DensityMethod::Summation {
                shepard: sph.shepard,
            },
            proto::DensitySpec::Continuity => DensityMethod::Continuity,
        },
        integrator: match sph.integrator {
            proto::IntegratorSpec::VerletDkd => Integrator::VerletDkd,
            proto::IntegratorSpec::LeapfrogKdk => Integrator::LeapfrogKdk,
        },
        time: time(&case.time),
        shepard_every: sph.shepard_every,
        precision: match sph.precision {
            proto::PrecisionSpec::F64 => Precision::F64,
            proto::PrecisionSpec::Mixed => Precision::Mixed,
        },
    }
}

fn kernel(k: proto::KernelSpec) -> Kernel {
    match k {
        proto::KernelSpec::CubicSpline => Kernel::CubicSpline,
        proto::KernelSpec::QuinticSpline => Kernel::QuinticSpline,
        proto::KernelSpec::WendlandC2 => Kernel::WendlandC2,
        proto::KernelSpec::WendlandC4 => Kernel::WendlandC4,
    }
}

fn time(t: &proto::TimeSpec) -> TimeControl {
    TimeControl {
        end: t.end,
        cfl: t.cfl,
        acceleration_factor: t.acceleration_factor,
        fixed_dt: t.dt,
        dt_min: t.resolved_dt_min(),
        max_steps: t.max_steps,
    }
}

/// The terms of a case. δ-SPH and EDAC take the sound speed of the tait equation of state, as
/// validation resolved it (given, or 10 × the expected maximum speed).
fn terms(case: &proto::Case) -> Terms {
    let physics = &case.physics;
    let c0 = case.sound_speed();
    Terms {
        eos: eos(case),
        viscosity: viscosity(physics.viscosity),
        viscosity_switch: viscosity_switch(physics),
        conductivity: match physics.conductivity {
            proto::ConductivitySpec::None => None,
            proto::ConductivitySpec::Price2008 { alpha_u } => Some(Price2008 { alpha_u }),
        },
        conductivity_switch: conductivity_switch(physics),
        gravity: physics.gravity.as_deref().map(Gravity::from_components),
        physical_viscosity: match physics.physical_viscosity {
            proto::PhysicalViscositySpec::None => None,
            proto::PhysicalViscositySpec::Morris1997 { nu } => Some(Morris1997 { nu }),
        },
        delta_sph: case
            .sph
            .delta_sph
            .zip(c0)
            .map(|(delta, c0)| DeltaSph { delta, c0 }),
        wall_slip: match physics.wall.slip {
            proto::WallSlipSpec::NoSlip => WallSlip::NoSlip,
            proto::WallSlipSpec::FreeSlip => WallSlip::FreeSlip,
        },
        xsph: case.sph.xsph,
        transport: transport(case),
        edac: match (case.sph.pressure, c0) {
            (proto::PressureSpec::Edac { alpha }, Some(c0)) => Some(Edac { alpha, c0 }),
            _ => None,
        },
    }
}

fn eos(case: &proto::Case) -> Eos {
    match case.physics.eos {
        proto::EosSpec::IdealGas { gamma } => Eos::IdealGas(IdealGas { gamma }),
        proto::EosSpec::Tait {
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
            background_pressure: if transport(case).is_some() {
                0.0
            } else {
                background_pressure
            },
        }),
    }
}

/// The transport velocity, with the tait background pressure it corrects by.
fn transport(case: &proto::Case) -> Option<TransportVelocity> {
    match (case.sph.shifting, case.physics.eos) {
        (
            proto::ShiftingSpec::TransportVelocity,
            proto::EosSpec::Tait {
                background_pressure,
                ..
            },
        ) => Some(TransportVelocity {
            background_pressure,
        }),
        _ => None,
    }
}

fn viscosity(v: proto::ViscositySpec) -> Option<Viscosity> {
    match v {
        proto::ViscositySpec::None => None,
        proto::ViscositySpec::Monaghan1992 {
            alpha,
            beta,
            epsilon,
        } => Some(Viscosity::Monaghan1992(Monaghan1992 {
            alpha,
            beta,
            epsilon,
        })),
        proto::ViscositySpec::Cleary1998 { alpha, epsilon } => {
            Some(Viscosity::Cleary1998(Cleary1998 { alpha, epsilon }))
        }
        proto::ViscositySpec::Monaghan1997 { alpha, beta } => {
            Some(Viscosity::Monaghan1997(Monaghan1997 { alpha, beta }))
        }
    }
}

/// The viscosity switch, whose ceiling is the viscosity's α (validation allows it only with a
/// viscosity that has one).
fn viscosity_switch(physics: &proto::Physics) -> Option<MorrisMonaghan1997> {
    match (physics.viscosity_switch, physics.viscosity) {
        (
            proto::ViscositySwitchSpec::MorrisMonaghan1997 { alpha_min, decay },
            proto::ViscositySpec::Monaghan1992 { alpha, .. }
            | proto::ViscositySpec::Monaghan1997 { alpha, .. },
        ) => Some(MorrisMonaghan1997 {
            alpha_min,
            alpha_max: alpha,
            decay,
        }),
        _ => None,
    }
}

/// The conductivity switch, whose ceiling is the conductivity's α_u.
fn conductivity_switch(physics: &proto::Physics) -> Option<Price2008Switch> {
    match (physics.conductivity_switch, physics.conductivity) {
        (
            proto::ConductivitySwitchSpec::Price2008 { alpha_u_min, decay },
            proto::ConductivitySpec::Price2008 { alpha_u },
        ) => Some(Price2008Switch {
            alpha_min: alpha_u_min,
            alpha_max: alpha_u,
            decay,
        }),
        _ => None,
    }
}
