//! The per-block initial-state fields (`energy_injection`, `radial_velocity`) and the Sedov and
//! Noh references: the extreme presets validate, and each bad value is refused at its pointer.

mod common;

use common::refused;
use serde_json::{json, Value};
use sph_proto::{parse_case, Limits, NohSpec, Reference, SedovSpec};

fn extreme(name: &str) -> Value {
    let path = format!(
        "{}/../cases/extreme/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_blast_presets_validate_with_their_references() {
    let sedov = parse_case(&extreme("sedov_2d").to_string(), &Limits::default()).unwrap();
    let inj = sedov.blocks[0].energy_injection.as_ref().unwrap();
    assert_eq!((inj.energy, inj.radius), (1.0, 0.02));
    assert!(
        matches!(sedov.reference, Some(Reference::Sedov(SedovSpec { energy, .. })) if energy == 1.0)
    );
    let noh = parse_case(&extreme("noh_2d").to_string(), &Limits::default()).unwrap();
    assert_eq!(noh.blocks[0].radial_velocity.as_ref().unwrap().speed, -1.0);
    assert!(matches!(noh.reference, Some(Reference::Noh(NohSpec { speed, .. })) if speed == 1.0));
}

#[test]
fn an_injection_with_a_pressure_instead_of_an_internal_energy() {
    let mut c = extreme("sedov_2d");
    let b = c["particles"][0].as_object_mut().unwrap();
    b.remove("internal_energy");
    b.insert("pressure".into(), json!(1e-6));
    refused(
        c,
        "/particles/0/energy_injection",
        "needs the block's internal_energy",
    );
}

#[test]
fn an_injection_radius_that_holds_no_particle() {
    let mut c = extreme("sedov_2d");
    c["particles"][0]["energy_injection"]["radius"] = json!(0.001);
    refused(
        c,
        "/particles/0/energy_injection/radius",
        "no particle of the block lies within 0.001",
    );
}

#[test]
fn an_injection_outside_its_block() {
    let mut c = extreme("sedov_2d");
    c["particles"][0]["energy_injection"]["centre"] = json!([0.7, 0.0]);
    refused(
        c,
        "/particles/0/energy_injection/centre",
        "must lie inside the block's box",
    );
}

#[test]
fn a_negative_injected_energy() {
    let mut c = extreme("sedov_2d");
    c["particles"][0]["energy_injection"]["energy"] = json!(-1.0);
    refused(
        c,
        "/particles/0/energy_injection/energy",
        "must be > 0, got -1",
    );
}

#[test]
fn a_radial_velocity_together_with_a_velocity() {
    let mut c = extreme("noh_2d");
    c["particles"][0]["velocity"] = json!([0.0, 0.0]);
    refused(
        c,
        "/particles/0/radial_velocity",
        "give either velocity or radial_velocity",
    );
}

#[test]
fn a_noh_reference_in_1d_and_a_sedov_centre_outside_the_domain() {
    let mut c = extreme("woodward_colella_1d");
    c["reference"] = json!({ "noh": { "speed": 1.0, "density": 1.0, "centre": [0.5] } });
    refused(c, "/reference/noh", "needs dimension 2 to 3");
    let mut c = extreme("sedov_2d");
    c["reference"]["sedov"]["centre"] = json!([2.0, 0.0]);
    refused(c, "/reference/sedov/centre", "must lie inside the domain");
}
