//! Every numerical option on the Sod tube. Each is a consistent discretisation of the same
//! problem, so each must stay within 1.5× of the preset's bar (L1(ρ) ≤ 0.0045 → 0.00675), keep
//! energy to 1e-3 and place the shock within 2h. Fixed h is the exception: a fixed h cannot
//! follow the 2.3× expansion of the rarefaction (the support falls below one spacing), so it is
//! checked on a mild tube instead.

use serde_json::{json, Value};
use sph_runner::{self as runner, Quiet};

fn sod() -> Value {
    let path = format!("{}/../cases/sod_1d.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn l1(case: &Value) -> f64 {
    let case = sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap();
    let s = runner::run(&case, &mut Quiet).unwrap();
    assert!(
        s.energy_drift().abs() <= 1e-3,
        "energy drift {}",
        s.energy_drift()
    );
    let e = s.shock_tube.unwrap();
    let f = &s.final_frame;
    let xe = e.exact_shock_position.unwrap();
    let near = (0..f.x.len())
        .min_by(|&a, &b| (f.x[a][0] - xe).abs().total_cmp(&(f.x[b][0] - xe).abs()))
        .unwrap();
    assert!((e.shock_position.unwrap() - xe).abs() <= 2.0 * f.h[near]);
    e.l1_density
}

#[test]
fn every_option_stays_accurate() {
    let variants = [
        ("/physics/viscosity", json!({"monaghan1992": {}})),
        ("/physics/viscosity", json!({"cleary1998": {}})),
        ("/physics/conductivity", json!("none")),
        (
            "/physics/viscosity_switch",
            json!({"morris_monaghan1997": {}}),
        ),
        ("/physics/conductivity_switch", json!({"price2008": {}})),
        ("/sph/integrator", json!("leapfrog_kdk")),
        ("/sph/density", json!("continuity")),
        ("/sph/shepard", json!(true)),
        ("/sph/kernel", json!("cubic_spline")),
        ("/sph/kernel", json!("wendland_c2")),
        ("/sph/kernel", json!("wendland_c4")),
    ];
    let mut failures = vec![];
    for (pointer, value) in &variants {
        let mut case = sod();
        let (parent, key) = pointer.rsplit_once('/').unwrap();
        case.pointer_mut(parent).unwrap()[key] = value.clone();
        let name = format!("{pointer} = {value}");
        let e = l1(&case);
        println!("{name}: L1(ρ) = {e:.5}");
        if e > 0.00675 {
            failures.push(format!("{name}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn fixed_h_converges_on_a_weak_tube() {
    // A fixed h keeps h/Δx at its initial value, so where the density changes the kernel sums
    // carry an O(1) discretisation error that refinement does not remove (on the Sod tube the
    // contact then sits at a 2 % pressure jump). It is meant for nearly incompressible flows:
    // on a weak tube (ratios 1.25) it must converge like the adaptive scheme (≥ 1.5× per halving).
    let mild = |spacing: f64| {
        let mut c = sod();
        for b in c["particles"].as_array_mut().unwrap() {
            b["spacing"] = json!(spacing);
        }
        c["particles"][1]["density"] = json!(0.8);
        c["particles"][1]["pressure"] = json!(0.8);
        c["reference"]["shock_tube"]["right"] = json!({"density": 0.8, "pressure": 0.8});
        c["sph"]["smoothing_length"] = json!("fixed");
        c
    };
    let (coarse, fine) = (l1(&mild(0.0025)), l1(&mild(0.00125)));
    println!("weak tube, fixed h: L1(ρ) {coarse:.5} → {fine:.5}");
    assert!(coarse / fine >= 1.5, "{coarse} → {fine}");
    let mut adaptive = mild(0.00125);
    adaptive["sph"]["smoothing_length"] = json!("adaptive");
    let adaptive = l1(&adaptive);
    println!("weak tube, adaptive h: L1(ρ) {adaptive:.5}");
    assert!(
        fine <= 1.5 * adaptive,
        "fixed {fine} vs adaptive {adaptive}"
    );
}

#[test]
fn pinned_switches_reproduce_the_constant_coefficient_run() {
    // With each floor equal to its ceiling (the viscosity's α, the conductivity's α_u), the
    // switches' coefficients never move (no decay above the floor, no room below the ceiling),
    // so the per-pair means are the constants and the run must match the one without switches
    // to the last bit: the switches' state is threaded through both integrators and the ghosts
    // without perturbing anything else.
    for integrator in ["verlet_dkd", "leapfrog_kdk"] {
        let mut plain = sod();
        plain["sph"]["integrator"] = json!(integrator);
        let mut pinned = plain.clone();
        pinned["physics"]["viscosity_switch"] = json!({"morris_monaghan1997": {"alpha_min": 1.0}});
        let run = |c: &Value| {
            let c = sph_proto::parse_case(&c.to_string(), &Default::default()).unwrap();
            runner::run(&c, &mut Quiet).unwrap()
        };
        let (a, b) = (run(&plain), run(&pinned));
        assert_eq!(a.steps, b.steps, "{integrator}");
        assert_eq!(a.final_frame.x, b.final_frame.x, "{integrator}");
        assert_eq!(a.final_frame.rho, b.final_frame.rho, "{integrator}");
        assert_eq!(a.final_frame.u, b.final_frame.u, "{integrator}");
    }
}
