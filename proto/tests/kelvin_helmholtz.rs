//! The Kelvin–Helmholtz preset validates; its shear layers and reference refuse bad input with
//! the field's pointer and the reason.

mod common;

use common::refused;
use serde_json::{json, Value};
use sph_proto::{parse_case, KelvinHelmholtzSpec, Limits, Reference, VelocityFieldSpec};

fn preset() -> Value {
    let path = format!(
        "{}/../cases/extreme/kelvin_helmholtz_2d.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const FIELD: &str = "/particles/0/velocity_field";

#[test]
fn the_preset_validates() {
    let case = parse_case(&preset().to_string(), &Limits::default()).unwrap();
    assert_eq!(
        case.blocks[0].velocity_field,
        Some(VelocityFieldSpec::ShearLayers {
            speed_difference: 1.0,
            thickness: 0.05,
            seed_amplitude: 0.01,
            seed_modes: 1,
        })
    );
    assert_eq!(
        case.reference,
        Some(Reference::KelvinHelmholtz(KelvinHelmholtzSpec {
            linear_phase: [0.5, 1.6]
        }))
    );
    // The streams at ±Δv/2 plus the seed bound the speed.
    assert!((case.expected_max_speed() - 0.51).abs() < 1e-12);
}

#[test]
fn bad_shear_layers_are_refused() {
    let layers = |key: &str, value: Value| {
        let mut c = preset();
        c["particles"][0]["velocity_field"]["shear_layers"][key] = value;
        c
    };
    let p = format!("{FIELD}/shear_layers");
    refused(
        layers("speed_difference", json!(0.0)),
        &format!("{p}/speed_difference"),
        "> 0",
    );
    refused(
        layers("thickness", json!(-0.1)),
        &format!("{p}/thickness"),
        "≥ 0",
    );
    refused(
        layers("seed_amplitude", json!(0.0)),
        &format!("{p}/seed_amplitude"),
        "> 0",
    );
    refused(
        layers("seed_modes", json!(0)),
        &format!("{p}/seed_modes"),
        "at least 1",
    );
}

#[test]
fn bad_references_are_refused() {
    let mut c = preset();
    c["reference"]["kelvin_helmholtz"]["linear_phase"] = json!([1.0, 0.5]);
    refused(c, "/reference/kelvin_helmholtz/linear_phase", "t0 < t1");

    let mut c = preset();
    c["reference"]["kelvin_helmholtz"]["linear_phase"] = json!([0.5, 3.0]);
    refused(c, "/reference/kelvin_helmholtz/linear_phase/1", "time.end");

    let mut c = preset();
    c["particles"][0]["velocity_field"] = Value::Null;
    c["particles"][0]
        .as_object_mut()
        .unwrap()
        .remove("velocity_field");
    refused(c, "/reference/kelvin_helmholtz", "shear_layers");
}
