//! Cases whose every input is finite and in range but whose derived quantities (a particle's
//! mass, h, the kernel's scale, an ideal gas's energy and sound speed, a liquid's c0 and
//! stiffness) underflow or overflow: refused at the pointer of the input that causes it, naming
//! the quantity (issue #12: a density of 5e-324 used to pass, then panic in the engine). And the
//! number of output frames a case asks for is bounded.

mod common;

use common::refused;
use serde_json::{json, Value};
use sph_proto::{parse_case, FieldError, Limits};

/// A 1D gas of 100 particles in a box of width `width`, no reference.
fn gas(width: f64) -> Value {
    json!({
        "name": "scales",
        "dimension": 1,
        "domain": { "min": [0.0], "max": [width], "boundaries": ["periodic"] },
        "particles": [{ "box": { "min": [0.0], "max": [width] }, "spacing": width / 100.0,
                        "density": 1.0, "pressure": 1.0 }],
        "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } } },
        "time": { "end": 0.1 }
    })
}

/// A 2D column of liquid under gravity in a solid tank.
fn liquid() -> Value {
    json!({
        "name": "liquid",
        "dimension": 2,
        "domain": { "min": [0.0, 0.0], "max": [1.0, 1.0], "boundaries": ["solid", "solid"] },
        "particles": [{ "box": { "min": [0.0, 0.0], "max": [0.5, 0.5] }, "spacing": 0.05,
                        "density": 1000.0 }],
        "physics": { "eos": { "tait": { "rho0": 1000.0 } }, "gravity": [0.0, -9.81] },
        "sph": { "density": "continuity" },
        "time": { "end": 0.1 }
    })
}

#[test]
fn the_cases_here_are_valid_as_given() {
    for case in [gas(1.0), liquid()] {
        parse_case(&case.to_string(), &Limits::default()).unwrap();
    }
}

#[test]
fn a_mass_that_underflows() {
    // Issue #12's case: the smallest subnormal density.
    let mut c = gas(1.0);
    c["particles"][0]["density"] = json!(5e-324);
    refused(
        c,
        "/particles/0/density",
        "the derived particle mass density·spacing^d underflows",
    );
}

#[test]
fn a_kernel_scale_that_overflows() {
    // h ≈ 1.2e-160 is a normal float, 1/h² is not.
    let c = gas(1e-158);
    refused(
        c,
        "/particles/0/spacing",
        "the derived kernel gradient scale 1/h^(d+1) overflows",
    );
}

#[test]
fn an_internal_energy_that_overflows() {
    let mut c = gas(1.0);
    c["particles"][0]["density"] = json!(1e-200);
    c["particles"][0]["pressure"] = json!(1e200);
    refused(
        c,
        "/particles/0/pressure",
        "the derived specific internal energy u = P/((γ−1)ρ) overflows",
    );
}

#[test]
fn a_pressure_that_underflows() {
    let mut c = gas(1.0);
    c["particles"][0]["pressure"] = json!(null);
    c["particles"][0]["internal_energy"] = json!(1e-300);
    c["particles"][0]["density"] = json!(1e-20);
    refused(
        c,
        "/particles/0/internal_energy",
        "the derived pressure P = (γ−1)ρu underflows",
    );
}

#[test]
fn a_liquid_stiffness_that_overflows() {
    let mut c = liquid();
    c["physics"]["eos"]["tait"]["c0"] = json!(1e160);
    refused(
        c,
        "/physics/eos/tait/c0",
        "the derived stiffness B = ρ0·c0²/γ overflows",
    );
    // Without c0 it is derived: 10 × the expected maximum speed.
    let mut c = liquid();
    c["physics"]["expected_max_speed"] = json!(1e160);
    refused(
        c,
        "/physics/eos/tait",
        "the derived stiffness B = ρ0·c0²/γ (c0 = 10 × the expected maximum speed) overflows",
    );
}

#[test]
fn more_frames_than_the_limit() {
    // Issue #12: 1e-300 on sod_1d held the job at step 1 for good.
    let mut c = common::sod_1d();
    c["output"]["frame_interval"] = json!(1e-300);
    refused(
        c,
        "/output/frame_interval",
        "asks for 2e299 frames (time.end 0.2 / frame_interval 1e-300, and the frame at t = 0), \
         more than the limit 100000",
    );
    // The limit is the caller's: sod_1d asks for 0.2 / 0.01 + 1 = 21 frames.
    let text = common::sod_1d().to_string();
    let limits = |max_frames| Limits {
        max_frames,
        ..Limits::default()
    };
    assert!(parse_case(&text, &limits(21)).is_ok());
    let err = parse_case(&text, &limits(20)).unwrap_err();
    assert_eq!(
        err.errors(),
        vec![FieldError::new(
            "/output/frame_interval",
            "asks for 21 frames (time.end 0.2 / frame_interval 0.01, and the frame at t = 0), \
             more than the limit 20: give a frame_interval of at least 0.010526316"
        )]
    );
}

#[test]
fn a_gravity_whose_magnitude_overflows() {
    // Each component is a finite float; |g|² is not. Before, the case was told that without
    // gravity c0 could not be derived.
    let mut c = liquid();
    c["physics"]["gravity"] = json!([0.0, -1e300]);
    refused(c, "/physics/gravity", "the derived magnitude |g| overflows");
}
