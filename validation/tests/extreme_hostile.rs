//! Hostile parameters (issue #6): each one ends in a clear validation error naming the field, or
//! a clear engine error naming the step and the cause, or (where the input is legitimate
//! physics) a correct run. Never a panic, never a hang.

use sph_validation::preset_json;

use serde_json::{json, Value};
use sph_engine::{EngineError, InitialParticles, Simulation};
use sph_runner::{self as runner, Quiet, RunError};

fn sod(edit: impl FnOnce(&mut Value)) -> Value {
    let mut c = preset_json("sod_1d");
    edit(&mut c);
    c
}

/// The validation errors of `case` as `(pointer, detail)`, or the case.
fn validate(case: &Value) -> Result<sph_proto::Case, Vec<(String, String)>> {
    sph_proto::parse_case(&case.to_string(), &Default::default()).map_err(|e| match e {
        sph_proto::CaseError::Invalid(v) => {
            v.0.into_iter().map(|f| (f.pointer, f.detail)).collect()
        }
        other => vec![(String::new(), other.to_string())],
    })
}

fn run(case: &Value) -> Result<runner::RunSummary, RunError> {
    runner::run(&validate(case).expect("valid case"), &mut Quiet)
}

fn engine_error(case: &Value) -> EngineError {
    match run(case) {
        Err(RunError::Engine(e)) => e,
        Err(other) => panic!("expected an engine error, got {other}"),
        Ok(_) => panic!("expected an engine error, the run succeeded"),
    }
}

#[test]
fn a_tiny_eta_is_a_validation_error() {
    let e = validate(&sod(|c| c["sph"]["eta"] = json!(0.01))).unwrap_err();
    assert_eq!(e[0].0, "/sph/eta", "{e:?}");
    assert!(e[0].1.contains("[0.5, 4]"), "{e:?}");
}

#[test]
fn a_tiny_spacing_is_refused_before_anything_is_allocated() {
    let e = validate(&sod(|c| c["particles"][0]["spacing"] = json!(1e-12))).unwrap_err();
    assert_eq!(e[0].0, "/particles/0/spacing", "{e:?}");
    assert!(e[0].1.contains("more than the limit"), "{e:?}");
}

#[test]
fn a_smoothing_length_too_small_for_the_kernel_fails_at_step_0_naming_h() {
    // η = 0.5 with the quintic spline: the support (1.5 spacings) holds too little mass for a
    // fixed point of h = η (m/ρ)^(1/d), so h collapses towards 0. The engine says so.
    let e = engine_error(&sod(|c| c["sph"]["eta"] = json!(0.5)));
    assert!(
        matches!(e, EngineError::SmoothingLength { step: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("raise sph.eta"), "{e}");
}

#[test]
fn a_fixed_step_far_too_large_stops_before_the_first_step() {
    // dt = 0.01 is a Courant number of ~10 on the dense side of the tube.
    let e = engine_error(&sod(|c| c["time"]["dt"] = json!(0.01)));
    let EngineError::Unstable {
        step,
        quantity,
        ref reason,
    } = e
    else {
        panic!("expected Unstable, got {e}");
    };
    assert_eq!((step, quantity), (1, "time step"), "{e}");
    assert!(reason.contains("Courant number"), "{e}");
    // A fixed step within the limit runs (and conserves energy like the adaptive one).
    let ok = run(&sod(|c| c["time"]["dt"] = json!(2e-4))).unwrap();
    assert!(ok.energy_drift().abs() < 1e-3, "{}", ok.energy_drift());
}

#[test]
fn a_step_larger_than_the_run_is_a_validation_error() {
    let e = validate(&sod(|c| c["time"]["dt"] = json!(1.0))).unwrap_err();
    assert_eq!(e[0].0, "/time/dt", "{e:?}");
}

#[test]
fn one_particle_in_a_walled_box_stays_at_rest() {
    // A single particle between mirror walls is a uniform gas at rest: legitimate, and the run
    // must say so (its mirror images push equally from both sides).
    let s = run(&sod(|c| {
        c["particles"] = json!([{ "box": { "min": [-0.5], "max": [0.5] }, "spacing": 1.0,
                                  "density": 1.0, "pressure": 1.0 }]);
        c.as_object_mut().unwrap().remove("reference");
    }))
    .unwrap();
    let f = &s.final_frame;
    assert_eq!(f.x.len(), 1);
    assert!(f.x[0][0].abs() < 1e-12 && f.v[0][0].abs() < 1e-12, "{f:?}");
    assert!(s.energy_drift().abs() < 1e-12);
}

#[test]
fn two_particles_in_a_walled_box_stay_symmetric() {
    let s = run(&sod(|c| {
        c["particles"] = json!([{ "box": { "min": [-0.5], "max": [0.5] }, "spacing": 0.5,
                                  "density": 1.0, "pressure": 1.0 }]);
        c.as_object_mut().unwrap().remove("reference");
    }))
    .unwrap();
    let f = &s.final_frame;
    assert_eq!(f.x.len(), 2);
    assert!((f.x[0][0] + f.x[1][0]).abs() < 1e-12, "{:?}", f.x);
    assert!(f.rho.iter().all(|r| r.is_finite() && *r > 0.0));
}

#[test]
fn two_particles_on_a_periodic_axis_are_too_few_for_the_kernel() {
    let e = engine_error(&sod(|c| {
        c["domain"]["boundaries"] = json!(["periodic"]);
        c["particles"] = json!([{ "box": { "min": [-0.5], "max": [0.5] }, "spacing": 0.5,
                                  "density": 1.0, "pressure": 1.0 }]);
        c.as_object_mut().unwrap().remove("reference");
    }));
    assert!(
        matches!(e, EngineError::PeriodicTooNarrow { axis: 0, .. }),
        "{e}"
    );
}

#[test]
fn coincident_particles_are_refused() {
    // From a case: two blocks filling the same box would place particles on top of each other.
    let e = validate(&sod(|c| c["particles"][1] = c["particles"][0].clone())).unwrap_err();
    assert_eq!(e[0].0, "/particles/1/box", "{e:?}");
    assert!(e[0].1.contains("overlaps"), "{e:?}");
    // Given to the engine directly: refused at set-up, naming both particles.
    let scene = sph_runner::scene::scene_from_case(&validate(&preset_json("sod_1d")).unwrap());
    let mut init: InitialParticles<1> = scene.particles().unwrap();
    init.x[7] = init.x[3];
    let Err(e) = Simulation::new(scene.config::<1>().unwrap(), init) else {
        panic!("coincident particles accepted");
    };
    assert!(
        matches!(e, EngineError::InvalidScene(ref s) if s.contains("particles 3 and 7 coincide")),
        "{e}"
    );
}

#[test]
fn a_density_ratio_of_1e3_runs_to_the_end_positive_and_conservative() {
    // `cases/extreme/density_ratio_1e3.json`: a shock tube (1, 0, 1 | 1e-3, 0, 1e-3) on one
    // lattice spacing, so the particle masses differ 1000-fold across the contact. It must run
    // to its end with positive, finite density and pressure and conserve energy; its accuracy
    // is reported (the contact with a 1000-fold mass jump is where standard SPH is weakest).
    let path = format!(
        "{}/../cases/extreme/density_ratio_1e3.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let case: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let s = run(&case).unwrap();
    let f = &s.final_frame;
    assert!(f.rho.iter().all(|r| r.is_finite() && *r > 0.0));
    assert!(f.p.iter().all(|p| p.is_finite() && *p > 0.0));
    assert!(s.energy_drift().abs() < 1e-3, "{}", s.energy_drift());
    let e = s.shock_tube.unwrap();
    println!(
        "density ratio 1e3: L1 ρ {:.5}, P {:.5}; shock at {:.4} (exact {:.4}); energy drift \
         {:+.2e}",
        e.l1_density,
        e.l1_pressure,
        e.shock_position.unwrap_or(f64::NAN),
        e.exact_shock_position.unwrap_or(f64::NAN),
        s.energy_drift()
    );
}
