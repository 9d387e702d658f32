//! The frames a run writes and returns are those of its state refreshed in place
//! (`AnySimulation::refresh_state`): density and pressure at the frame's own positions, made
//! without changing the run. Each way of making one — the borrowed frame between steps
//! (`refreshed_frame`), the final frame a run gives its observer, and the summary's frame that
//! owns the consumed simulation's arrays — must give exactly that, for every density method and
//! pressure closure: summation density (a gas), the continuity equation with the Tait EOS, and
//! the continuity equation with EDAC, whose pressure is its own state and not the EOS's.

use sph_engine::{AnySimulation, Frame};
use sph_runner::{run_with, Observer, ObserverError, RunOptions, Start};

/// A preset with its spacing scaled by `coarsen`, and `sph` settings overridden.
fn preset(name: &str, coarsen: f64, sph: &[(&str, &str)]) -> sph_proto::Case {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for block in case["particles"].as_array_mut().unwrap() {
        let s = block["spacing"].as_f64().unwrap();
        block["spacing"] = serde_json::json!(s * coarsen);
    }
    for (key, value) in sph {
        case["sph"][key] = serde_json::json!(value);
    }
    sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap()
}

/// The frames an observer is given.
#[derive(Default)]
struct Frames(Vec<Frame<'static>>);

impl Observer for Frames {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.0.push(f.to_owned_frame());
        Ok(())
    }
}

fn assert_same(name: &str, what: &str, a: &Frame, b: &Frame) {
    assert_eq!(
        (a.step, a.t.to_bits()),
        (b.step, b.t.to_bits()),
        "{name}, {what}"
    );
    assert_eq!(a.x, b.x, "{name}, {what}: positions");
    assert_eq!(a.v, b.v, "{name}, {what}: velocities");
    assert_eq!(a.rho, b.rho, "{name}, {what}: densities");
    assert_eq!(a.p, b.p, "{name}, {what}: pressures");
    assert_eq!(a.u, b.u, "{name}, {what}: internal energies");
    assert_eq!(a.h, b.h, "{name}, {what}: smoothing lengths");
    assert_eq!(a.m, b.m, "{name}, {what}: masses");
}

fn frames_are_the_refreshed_state(name: &str, case: &sph_proto::Case, steps: u64) {
    let scene = sph_runner::scene::scene_from_case(case);
    let mut sim = AnySimulation::new(&scene).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let mut refreshed = sim.clone();
    refreshed.refresh_state().unwrap();
    let expected = refreshed.frame().into_owned();
    let stale = sim.frame();
    if scene.terms.edac.is_none() {
        // The state as the integrator leaves it differs, or the test would show nothing.
        assert!(
            stale.rho != expected.rho || stale.p != expected.p,
            "{name}: refreshing changed nothing"
        );
    } else {
        // EDAC's pressure is its own state, and not the EOS pressure of the density, so a
        // frame that took the EOS's would fail below.
        assert_eq!(
            stale.p, expected.p,
            "{name}: refreshing changed EDAC's pressure"
        );
        let eos = scene.terms.eos;
        let of_rho: Vec<f64> = expected
            .rho
            .iter()
            .map(|&rho| eos.pressure_and_sound_speed(rho, 0.0).0)
            .collect();
        assert_ne!(*expected.p, of_rho, "{name}: EDAC's pressure is the EOS's");
    }
    drop(stale);

    assert_same(
        name,
        "refreshed_frame",
        &sim.refreshed_frame().unwrap(),
        &expected,
    );

    let mut seen = Frames::default();
    let summary = run_with(
        case,
        &mut seen,
        RunOptions {
            stop_after_steps: Some(steps),
            start: Start::Fresh,
            checkpoints: None,
        },
    )
    .unwrap();
    assert_same(
        name,
        "the observer's final frame",
        seen.0.last().unwrap(),
        &expected,
    );
    assert_same(
        name,
        "the summary's final frame",
        &summary.final_frame,
        &expected,
    );
}

#[test]
fn a_gas_frame_has_the_summation_density_at_its_positions() {
    frames_are_the_refreshed_state("sod_1d", &preset("sod_1d", 2.0, &[]), 20);
}

#[test]
fn a_liquid_frame_has_the_eos_pressure_of_its_continuity_density() {
    frames_are_the_refreshed_state("dam_break_2d", &preset("dam_break_2d", 2.0, &[]), 20);
}

#[test]
fn an_edac_frame_keeps_the_edac_pressure() {
    let case = preset("taylor_green_2d", 2.0, &[("density", "continuity")]);
    frames_are_the_refreshed_state("taylor_green_2d, continuity", &case, 20);
}
