//! The Sod shock tube (Sod 1978) against the exact Riemann solution, through the same path as
//! `sph run`: case JSON → validation → runner → engine.

use sph_validation::preset_json;

use serde_json::Value;
use sph_engine::reference::ShockTube;
use sph_runner::reference::CaseReference;
use sph_runner::{self as runner, Quiet, RunSummary};

fn run(case: &Value) -> (RunSummary, ShockTube) {
    let case = sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap();
    let Some(CaseReference::ShockTube(tube)) = CaseReference::from_case(&case).unwrap() else {
        panic!("a shock tube case");
    };
    (runner::run(&case, &mut Quiet).unwrap(), tube)
}

/// Multiplies every block's spacing by `factor`.
fn respace(mut case: Value, factor: f64) -> Value {
    for b in case["particles"].as_array_mut().unwrap() {
        b["spacing"] = (b["spacing"].as_f64().unwrap() * factor).into();
    }
    case
}

/// The 1D tube with the spacings of `case` (a 2D or 3D tube).
fn as_1d(case: &Value) -> Value {
    let mut one = preset_json("sod_1d");
    for (b1, b) in one["particles"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .zip(case["particles"].as_array().unwrap())
    {
        b1["spacing"] = b["spacing"].clone();
    }
    one
}

#[test]
fn sod_1d_preset_meets_the_l1_bar_and_places_the_shock() {
    let (s, tube) = run(&preset_json("sod_1d"));
    let e = s.shock_tube.unwrap();
    println!(
        "sod_1d: L1 ρ {:.5} v {:.5} P {:.5} u {:.5}",
        e.l1_density, e.l1_velocity, e.l1_pressure, e.l1_internal_energy
    );
    assert_eq!(s.particles, 450);
    // The bar, measured as the particle mean over −0.4 ≤ x ≤ 0.4.
    assert!(e.l1_density <= 0.0045, "L1(ρ) = {}", e.l1_density);
    assert_eq!(
        e.particles,
        (0..s.final_frame.x.len())
            .filter(|&i| s.final_frame.x[i][0].abs() <= 0.4)
            .count()
    );
    // The shock within 2 smoothing lengths of the exact position, h taken at the exact position.
    let (x, xe) = (e.shock_position.unwrap(), e.exact_shock_position.unwrap());
    let f = &s.final_frame;
    let near = (0..f.x.len())
        .min_by(|&a, &b| (f.x[a][0] - xe).abs().total_cmp(&(f.x[b][0] - xe).abs()))
        .unwrap();
    assert!(
        (x - xe).abs() <= 2.0 * f.h[near],
        "shock at {x}, exact {xe}, h {}",
        f.h[near]
    );
    // Adiabatic apart from the artificial terms, which conserve energy: only time-integration
    // error is left.
    assert!(
        s.energy_drift().abs() <= 1e-3,
        "energy drift {}",
        s.energy_drift()
    );
    // The exact solver's Sod values (Toro Table 4.2), as a check of the reference itself.
    assert!((tube.exact.star_pressure() - 0.30313).abs() < 1e-5);
}

#[test]
fn sod_1d_converges_when_the_spacing_is_halved() {
    let (coarse, _) = run(&preset_json("sod_1d"));
    let (fine, _) = run(&respace(preset_json("sod_1d"), 0.5));
    let (c, f) = (
        coarse.shock_tube.unwrap().l1_density,
        fine.shock_tube.unwrap().l1_density,
    );
    println!(
        "L1(ρ): {c:.5} at 400 + 50, {f:.5} at 800 + 100, ratio {:.2}",
        c / f
    );
    assert!(c / f >= 1.5, "L1 {c} → {f}: ratio {}", c / f);
}

fn multi_d_matches_1d(name: &str) {
    let case = preset_json(name);
    let bin = case["particles"][1]["spacing"].as_f64().unwrap();
    let (s, tube) = run(&case);
    let l1 = tube.cross_section_l1_density(&s.final_frame, bin);
    let (s1, tube1) = run(&as_1d(&case));
    let l1_1d = tube1.cross_section_l1_density(&s1.final_frame, bin);
    println!("{name}: cross-section L1(ρ) {l1:.5}; 1D at the same spacing {l1_1d:.5}");
    assert!(l1 <= 3.0 * l1_1d, "{name}: L1 {l1} > 3 × {l1_1d}");
    assert!(s.energy_drift().abs() <= 1e-3);
    // Nothing moves across the tube: the transverse momentum stays at round-off.
    let scale: f64 = s.final_frame.m.iter().sum::<f64>();
    for k in 1..3 {
        assert!(
            s.last.momentum[k].abs() < 1e-10 * scale,
            "transverse momentum {}",
            s.last.momentum[k]
        );
    }
}

#[test]
fn sod_2d_cross_section_matches_the_1d_profile() {
    multi_d_matches_1d("sod_2d");
}

#[test]
fn sod_3d_cross_section_matches_the_1d_profile() {
    multi_d_matches_1d("sod_3d");
}

#[test]
fn sod_1d_pysph_preset_meets_the_peer_figure() {
    // PySPH's sod_shocktube example: 640 + 80 equal-mass particles on [−0.5, 0.5], t = 0.15,
    // e = p/((γ−1)ρ) from the nominal densities. The issue quotes 0.0017 to 0.0019 for
    // PySPH's best schemes there; the bar is the upper end of that range, measured as our
    // particle mean over −0.4 ≤ x ≤ 0.4 (stricter than a mean over the whole tube, which also
    // counts the undisturbed particles near the walls).
    let case = preset_json("sod_1d_pysph");
    let (s, _) = run(&case);
    let e = s.shock_tube.unwrap();
    println!(
        "sod_1d_pysph: L1 ρ {:.5} v {:.5} P {:.5} u {:.5}",
        e.l1_density, e.l1_velocity, e.l1_pressure, e.l1_internal_energy
    );
    assert_eq!(s.particles, 720);
    assert!((s.final_frame.t - 0.15).abs() < 1e-12);
    assert!(e.l1_density <= 0.0019, "L1(ρ) = {}", e.l1_density);
    let (x, xe) = (e.shock_position.unwrap(), e.exact_shock_position.unwrap());
    let f = &s.final_frame;
    let near = (0..f.x.len())
        .min_by(|&a, &b| (f.x[a][0] - xe).abs().total_cmp(&(f.x[b][0] - xe).abs()))
        .unwrap();
    assert!(
        (x - xe).abs() <= 2.0 * f.h[near],
        "shock at {x}, exact {xe}"
    );
    // The switches only redistribute dissipation: energy is conserved as in the main preset.
    assert!(
        s.energy_drift().abs() <= 1e-3,
        "energy drift {}",
        s.energy_drift()
    );
}
