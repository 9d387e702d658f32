//! Random valid cases (issue #12's property test): proptest draws cases over the schema — gas
//! and liquid, 1D/2D/3D, the four kernels, every viscosity, the switches, mirror and solid walls,
//! open and periodic axes, EDAC, δ-SPH, XSPH, the transport velocity — writes each as JSON and
//! passes it through the real parser and validator, so only valid cases reach the run. Each
//! of 64 runs 20 steps (at most 1,000 particles) and either succeeds with finite diagnostics in every
//! record, or fails with an error that names the quantity and the step. No panic (proptest
//! reports one as a failure), no hang: an observer cancels a run that outlives its deadline,
//! which fails the test.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use serde_json::{json, Value};
use sph_proto::{DiagnosticsRecord, JobStatus, Limits};
use sph_runner::{run_job, JobSpec, Observer, ObserverError};

/// Steps per run.
const STEPS: u64 = 20;
/// The longest a run may take before it counts as a hang (20 steps of ≤ 1,000 particles take
/// well under a second in the optimised test profile).
const DEADLINE: Duration = Duration::from_secs(60);

/// What a case is drawn from.
#[derive(Debug, Clone)]
struct Draw {
    dimension: usize,
    liquid: bool,
    /// Lattice sites per axis.
    counts: Vec<usize>,
    boundaries: Vec<&'static str>,
    kernel: &'static str,
    eta: Option<f64>,
    adaptive: bool,
    continuity: bool,
    integrator: &'static str,
    /// 0 none, 1 monaghan1992, 2 cleary1998, 3 monaghan1997.
    viscosity: usize,
    viscosity_switch: bool,
    /// 0 default, 1 none, 2 price2008 with alpha_u 0.5 (gas only).
    conductivity: usize,
    conductivity_switch: bool,
    /// A second block along axis 0 with these density and pressure ratios.
    second_block: Option<(f64, f64)>,
    velocity: f64,
    jitter: Option<f64>,
    gravity: bool,
    edac: bool,
    delta_sph: Option<f64>,
    shepard_every: Option<u32>,
    xsph: Option<f64>,
    transport: bool,
    physical_viscosity: bool,
    free_slip: bool,
    frame_interval: f64,
}

fn draw() -> impl Strategy<Value = Draw> {
    let shape = (1usize..=3).prop_flat_map(|d| {
        let n = match d {
            1 => 24usize..49,
            2 => 10..17,
            _ => 7..10,
        };
        (
            Just(d),
            prop::collection::vec(n, d),
            prop::collection::vec(
                prop::sample::select(vec!["periodic", "wall", "solid", "none"]),
                d,
            ),
        )
    });
    let numerics = (
        prop::sample::select(vec![
            "cubic_spline",
            "quintic_spline",
            "wendland_c2",
            "wendland_c4",
        ]),
        prop::option::of(1.0f64..1.5),
        any::<bool>(),
        any::<bool>(),
        prop::sample::select(vec!["verlet_dkd", "leapfrog_kdk"]),
        0usize..4,
        any::<bool>(),
        0usize..3,
        any::<bool>(),
    );
    let state = (
        prop::option::of((0.125f64..1.0, 0.1f64..1.0)),
        -0.5f64..0.5,
        prop::option::of(0.0f64..0.3),
        any::<bool>(),
        1e-3f64..0.05,
    );
    let liquid = (
        any::<bool>(),
        any::<bool>(),
        prop::option::of(0.0f64..0.2),
        prop::option::of(1u32..10),
        prop::option::of(0.0f64..0.5),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    );
    (shape, numerics, state, liquid).prop_map(
        |(
            (dimension, counts, boundaries),
            (
                kernel,
                eta,
                adaptive,
                continuity,
                integrator,
                viscosity,
                viscosity_switch,
                conductivity,
                conductivity_switch,
            ),
            (second_block, velocity, jitter, gravity, frame_interval),
            (
                liquid,
                edac,
                delta_sph,
                shepard_every,
                xsph,
                transport,
                physical_viscosity,
                free_slip,
            ),
        )| Draw {
            dimension,
            liquid,
            counts,
            boundaries,
            kernel,
            eta,
            adaptive,
            continuity,
            integrator,
            viscosity,
            viscosity_switch,
            conductivity,
            conductivity_switch,
            second_block,
            velocity,
            jitter,
            gravity,
            edac,
            delta_sph,
            shepard_every,
            xsph,
            transport,
            physical_viscosity,
            free_slip,
            frame_interval,
        },
    )
}

/// The case JSON of a draw; options a draw's other choices rule out are left out, so that
/// almost every draw is valid (the rest are refused by the validator, never run).
fn case_json(d: &Draw) -> Value {
    let dim = d.dimension;
    let dx = 0.05;
    let extent: Vec<f64> = d.counts.iter().map(|&n| n as f64 * dx).collect();
    let last = dim - 1;
    // Gravity along the last axis, only when it is not periodic; a liquid under gravity fills
    // the lower 60 % of that axis (a column that can slump), otherwise the whole box.
    let gravity = d.gravity && d.boundaries[last] != "periodic";
    let mut top = extent.clone();
    if d.liquid && gravity {
        top[last] = (0.6 * d.counts[last] as f64).round().max(2.0) * dx;
    }
    let mut blocks = Vec::new();
    let velocity: Vec<f64> = (0..dim)
        .map(|k| if k == 0 { d.velocity } else { 0.0 })
        .collect();
    let block = |min: Vec<f64>, max: Vec<f64>, density: f64, pressure: f64| {
        let mut b = json!({
            "box": { "min": min, "max": max }, "spacing": dx,
            "density": if d.liquid { 1000.0 } else { density },
            "velocity": velocity,
        });
        if !d.liquid {
            b["pressure"] = json!(pressure);
        }
        if let Some(j) = d.jitter {
            b["jitter"] = json!(j);
        }
        b
    };
    match d.second_block {
        Some((density_ratio, pressure_ratio)) if d.counts[0] >= 4 && !d.liquid => {
            let split = (d.counts[0] / 2) as f64 * dx;
            let mut left_max = top.clone();
            left_max[0] = split;
            let mut right_min = vec![0.0; dim];
            right_min[0] = split;
            blocks.push(block(vec![0.0; dim], left_max, 1.0, 1.0));
            blocks.push(block(right_min, top.clone(), density_ratio, pressure_ratio));
        }
        _ => blocks.push(block(vec![0.0; dim], top.clone(), 1.0, 1.0)),
    }
    let gas_viscosity = |alpha: f64| match d.viscosity {
        0 => json!("none"),
        1 => json!({ "monaghan1992": { "alpha": alpha, "beta": 2.0 * alpha } }),
        2 => json!({ "cleary1998": { "alpha": alpha } }),
        _ => json!({ "monaghan1997": { "alpha": alpha, "beta": 2.0 } }),
    };
    let mut physics = if d.liquid {
        let background = if d.transport { 100.0 } else { 0.0 };
        json!({
            "eos": { "tait": { "rho0": 1000.0, "c0": 20.0, "background_pressure": background } },
            "viscosity": gas_viscosity(0.1),
            "wall": { "slip": if d.free_slip { "free_slip" } else { "no_slip" } },
        })
    } else {
        json!({
            "eos": { "ideal_gas": { "gamma": 1.4 } },
            "viscosity": gas_viscosity(1.0),
        })
    };
    let takes_switch = matches!(d.viscosity, 1 | 3);
    if d.viscosity_switch && takes_switch {
        physics["viscosity_switch"] = json!({ "morris_monaghan1997": { "alpha_min": 0.05 } });
    }
    if !d.liquid {
        match d.conductivity {
            1 => physics["conductivity"] = json!("none"),
            2 => physics["conductivity"] = json!({ "price2008": { "alpha_u": 0.5 } }),
            _ => {}
        }
        if d.conductivity_switch && d.conductivity != 1 {
            physics["conductivity_switch"] = json!({ "price2008": {} });
        }
    }
    if d.liquid && d.physical_viscosity {
        physics["physical_viscosity"] = json!({ "morris1997": { "nu": 1e-3 } });
    }
    if gravity {
        let g: Vec<f64> = (0..dim)
            .map(|k| if k == last { -9.81 } else { 0.0 })
            .collect();
        physics["gravity"] = json!(g);
    }
    let mut sph = json!({
        "kernel": d.kernel,
        "smoothing_length": if d.adaptive { "adaptive" } else { "fixed" },
        "density": if d.continuity { "continuity" } else { "summation" },
        "integrator": d.integrator,
    });
    if let Some(eta) = d.eta {
        sph["eta"] = json!(eta);
    }
    if d.continuity {
        if let Some(delta) = d.delta_sph.filter(|_| d.liquid) {
            sph["delta_sph"] = json!(delta);
        }
        if let Some(k) = d.shepard_every {
            sph["shepard_every"] = json!(k);
        }
    }
    if let Some(eps) = d.xsph {
        sph["xsph"] = json!(eps);
    }
    if d.liquid && d.transport {
        sph["shifting"] = json!("transport_velocity");
    }
    if d.liquid && d.edac {
        sph["pressure"] = json!({ "edac": { "alpha": 0.5 } });
    }
    json!({
        "name": "random",
        "dimension": dim,
        "domain": { "min": vec![0.0; dim], "max": extent, "boundaries": d.boundaries },
        "particles": blocks,
        "physics": physics,
        "sph": sph,
        "time": { "end": 1.0 },
        "output": { "frame_interval": d.frame_interval },
    })
}

/// Keeps every step's diagnostics and cancels the run past its deadline.
struct Watch {
    diagnostics: Vec<DiagnosticsRecord>,
    deadline: Instant,
}

impl Observer for Watch {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.diagnostics.push(*d);
        Ok(())
    }
    fn cancelled(&self) -> bool {
        Instant::now() > self.deadline
    }
}

/// Whether an error names the step and the quantity (every `EngineError` but the step limit,
/// which names the limit, and an invalid scene, which says what is wrong).
fn names_a_quantity(error: &str) -> bool {
    let quantities = [
        " has a non-finite ",
        " has a non-physical ",
        " is not finite ",
        "unstable (",
        "the time step ",
        "the smoothing length ",
        "the kernel support ",
        " left the domain ",
    ];
    (error.starts_with("step ") && quantities.iter().any(|q| error.contains(q)))
        || error.starts_with("the step limit ")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_valid_cases_succeed_finite_or_fail_named(d in draw()) {
        let text = case_json(&d).to_string();
        let case = match sph_proto::parse_case(&text, &Limits::default()) {
            Ok(case) => case,
            Err(e) => {
                // Refused at the edge, every problem at a pointer: never run.
                let errors = e.errors();
                prop_assert!(!errors.is_empty() && errors.iter().all(|f| f.pointer.starts_with('/')), "{e}");
                return Ok(());
            }
        };
        let mut watch = Watch { diagnostics: Vec::new(), deadline: Instant::now() + DEADLINE };
        let outcome = run_job(
            JobSpec { case: &case, case_json: &text, recording: None, stop_after_steps: Some(STEPS), start: sph_runner::Start::Fresh, checkpoints: None },
            &mut watch,
        );
        let status = &outcome.status;
        match status.status {
            JobStatus::Succeeded => {
                // 20 steps, unless the end time came first.
                let t_last = watch.diagnostics.last().map_or(0.0, |d| d.t);
                prop_assert!(status.step == STEPS || (t_last - 1.0).abs() < 1e-9, "{status:?}");
                prop_assert_eq!(watch.diagnostics.len() as u64, status.step + 1);
                for r in &watch.diagnostics {
                    // A non-finite number would serialise as null.
                    let json = serde_json::to_string(r).unwrap();
                    prop_assert!(!json.contains("null"), "step {}: {}", r.step, json);
                }
            }
            JobStatus::Failed => {
                let error = status.error.as_deref().unwrap_or("");
                prop_assert!(names_a_quantity(error), "failed without naming a quantity: {error}\n{text}");
            }
            other => prop_assert!(false, "{other:?} (a hang past {DEADLINE:?}?): {status:?}\n{text}"),
        }
    }
}

#[test]
fn most_draws_are_valid_and_most_valid_ones_run() {
    // The generator is useful only if it reaches the run: count over a fixed sample.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut valid, mut total) = (0, 0);
    for _ in 0..200 {
        let d = draw().new_tree(&mut runner).unwrap().current();
        total += 1;
        if sph_proto::parse_case(&case_json(&d).to_string(), &Limits::default()).is_ok() {
            valid += 1;
        }
    }
    assert!(valid * 10 >= total * 8, "{valid} of {total} draws valid");
}
