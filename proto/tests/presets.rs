//! The presets in `cases/` parse, validate to the documented lattices, and survive a
//! Spec → JSON → Spec round trip.

use sph_proto::{
    parse_case, parse_case_spec, validate_case, BoundarySpec, Case, CaseSpec, ConductivitySpec,
    ConductivitySwitchSpec, EosSpec, KernelSpec, Limits, Reference, ShockTube, SmoothingSpec,
    Thermo, ViscositySpec, ViscositySwitchSpec,
};

fn preset(name: &str) -> String {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn case(name: &str) -> Case {
    parse_case(&preset(name), &Limits::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

const PRESETS: [&str; 4] = ["sod_1d", "sod_2d", "sod_3d", "sod_1d_pysph"];

/// Relative closeness for masses computed from decimal spacings.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn sod_1d_is_the_lecture_exercise() {
    let case = case("sod_1d");
    assert_eq!(case.name, "sod_1d");
    assert_eq!(case.dimension, 1);
    assert_eq!(case.domain.boundaries, vec![BoundarySpec::Wall]);
    assert_eq!(case.blocks[0].counts, vec![400]);
    assert_eq!(case.blocks[1].counts, vec![50]);
    assert_eq!(case.particle_count(), 450);
    assert!(close(
        case.blocks[0].particle_mass(),
        case.blocks[1].particle_mass()
    ));
    assert_eq!(case.blocks[0].initial, Thermo::Pressure(1.0));
    assert_eq!(case.blocks[1].initial, Thermo::Pressure(0.1));
    assert_eq!(case.blocks[0].velocity, vec![0.0]);
    // The first particle sits half a spacing inside the box.
    assert!(close(case.blocks[0].position(&[0])[0], -0.5 + 0.000625));
    assert_eq!(case.physics.eos, EosSpec::IdealGas { gamma: 1.4 });
    assert_eq!(
        case.physics.viscosity,
        ViscositySpec::Monaghan1997 {
            alpha: 1.0,
            beta: 2.0
        }
    );
    assert_eq!(
        case.physics.conductivity,
        ConductivitySpec::Price2008 { alpha_u: 1.0 }
    );
    assert_eq!(case.physics.gravity, None);
    // The presets use the quintic M6 spline at its default η = 1.0 (ARCHITECTURE.md).
    assert_eq!(case.sph.kernel, KernelSpec::QuinticSpline);
    assert_eq!(case.sph.eta, 1.0);
    assert_eq!(case.sph.smoothing_length, SmoothingSpec::Adaptive);
    assert_eq!(case.sph.h_tolerance, 1e-6);
    assert_eq!(case.time.end, 0.2);
    assert_eq!(case.time.cfl, 0.3);
    assert_eq!(case.time.acceleration_factor, 0.25);
    assert_eq!(case.time.dt, None);
    assert!(close(case.time.resolved_dt_min(), 0.2e-10));
    assert_eq!(case.time.max_steps, 10_000_000);
    assert_eq!(case.output.frame_interval, 0.01);
    let Some(Reference::ShockTube(ShockTube {
        diaphragm,
        axis,
        left,
        right,
        region,
        ..
    })) = case.reference
    else {
        panic!("sod_1d has a shock-tube reference");
    };
    assert_eq!((diaphragm, axis, region), (0.0, 0, [-0.4, 0.4]));
    assert_eq!(
        (left.density, left.velocity, left.pressure),
        (1.0, 0.0, 1.0)
    );
    assert_eq!(
        (right.density, right.velocity, right.pressure),
        (0.125, 0.0, 0.1)
    );
}

#[test]
fn sod_2d_has_a_mass_ratio_of_two() {
    let case = case("sod_2d");
    assert_eq!(case.dimension, 2);
    assert_eq!(
        case.domain.boundaries,
        vec![BoundarySpec::Wall, BoundarySpec::Periodic]
    );
    assert_eq!(case.blocks[0].counts, vec![100, 20]);
    assert_eq!(case.blocks[1].counts, vec![50, 10]);
    assert_eq!(case.particle_count(), 2500);
    let ratio = case.blocks[0].particle_mass() / case.blocks[1].particle_mass();
    assert!(close(ratio, 2.0), "mass ratio {ratio}");
}

#[test]
fn sod_3d_has_equal_masses() {
    let case = case("sod_3d");
    assert_eq!(case.dimension, 3);
    assert_eq!(case.blocks[0].counts, vec![50, 20, 20]);
    assert_eq!(case.blocks[1].counts, vec![25, 10, 10]);
    assert_eq!(case.particle_count(), 20_000 + 2_500);
    assert!(close(
        case.blocks[0].particle_mass(),
        case.blocks[1].particle_mass()
    ));
}

#[test]
fn sod_1d_pysph_is_pysphs_setup_with_both_switches() {
    let case = case("sod_1d_pysph");
    assert_eq!(case.blocks[0].counts, vec![640]);
    assert_eq!(case.blocks[1].counts, vec![80]);
    assert!(close(
        case.blocks[0].particle_mass(),
        case.blocks[1].particle_mass()
    ));
    // PySPH sets e = p/((γ−1)ρ) from the nominal densities.
    assert_eq!(case.blocks[0].initial, Thermo::InternalEnergy(2.5));
    assert_eq!(case.blocks[1].initial, Thermo::InternalEnergy(2.0));
    assert_eq!(case.time.end, 0.15);
    assert_eq!(
        case.physics.viscosity_switch,
        ViscositySwitchSpec::MorrisMonaghan1997 {
            alpha_min: 0.1,
            decay: 0.1
        }
    );
    assert_eq!(
        case.physics.conductivity_switch,
        ConductivitySwitchSpec::Price2008 {
            alpha_u_min: 0.0,
            decay: 0.1
        }
    );
}

#[test]
fn presets_round_trip_through_json() {
    for name in PRESETS {
        let spec = parse_case_spec(&preset(name)).unwrap();
        let json = serde_json::to_string_pretty(&spec).unwrap();
        let again: CaseSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(spec, again, "{name}");
        let limits = Limits::default();
        assert_eq!(
            validate_case(&spec, &limits).unwrap(),
            validate_case(&again, &limits).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn try_from_uses_the_default_limits() {
    let spec = parse_case_spec(&preset("sod_1d")).unwrap();
    let case = Case::try_from(spec).unwrap();
    assert_eq!(case.particle_count(), 450);
}

#[test]
fn omitted_sections_take_their_documented_defaults() {
    let json = r#"{
        "name": "minimal", "dimension": 2,
        "domain": { "min": [0, 0], "max": [1, 1], "boundaries": ["periodic", "periodic"] },
        "particles": [{ "box": { "min": [0, 0], "max": [1, 1] }, "spacing": 0.25,
                        "density": 2, "internal_energy": 1.5 }],
        "sph": { "kernel": "wendland_c4", "smoothing_length": "fixed" },
        "time": { "end": 2.0 }
    }"#;
    let case = parse_case(json, &Limits::default()).unwrap();
    assert_eq!(case.blocks[0].counts, vec![4, 4]);
    assert_eq!(case.blocks[0].velocity, vec![0.0, 0.0]);
    assert_eq!(case.blocks[0].initial, Thermo::InternalEnergy(1.5));
    assert_eq!(case.physics.eos, EosSpec::IdealGas { gamma: 1.4 });
    assert_eq!(
        case.physics.viscosity,
        ViscositySpec::Monaghan1997 {
            alpha: 1.0,
            beta: 2.0
        }
    );
    assert_eq!(
        case.physics.conductivity,
        ConductivitySpec::Price2008 { alpha_u: 1.0 }
    );
    assert_eq!(case.sph.eta, 1.5);
    assert_eq!(case.sph.smoothing_length, SmoothingSpec::Fixed);
    assert_eq!(case.output.frame_interval, 0.1);
    assert_eq!(case.reference, None);
}

#[test]
fn variant_parameters_have_defaults() {
    let json = preset("sod_1d").replace(
        r#"{ "monaghan1997": { "alpha": 1.0, "beta": 2.0 } }"#,
        r#"{ "monaghan1992": {} }"#,
    );
    let case = parse_case(&json, &Limits::default()).unwrap();
    assert_eq!(
        case.physics.viscosity,
        ViscositySpec::Monaghan1992 {
            alpha: 1.0,
            beta: 2.0,
            epsilon: 0.01
        }
    );
}
