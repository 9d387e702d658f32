//! Creeping flow through a periodic square array of cylinders (issue 17; the benchmark of
//! Adami, Hu & Adams 2013, JCP 241:292, and Ellero & Adams 2011), driven by a body force g
//! along x on the fluid, periodic on both axes, one cylinder (a `sphere` wall region of three
//! layers, named `cylinder`) per cell of side L, against Sangani & Acrivos 1982 (Int. J.
//! Multiphase Flow 8:193, Table 1, square array, as transcribed in Basilisk's
//! src/test/cylinders.c): F/(μU) = 24.83 at c = 0.1 and 51.53 at c = 0.2, within 5 %.
//!
//! Their F is the force per cylinder per unit length of the equivalent mean pressure gradient,
//! F = ρ g L², and U the superficial velocity (1/L²)∫_fluid u dA. With the body force on the
//! fluid only, the fluid's momentum balance at steady state gives the drag the force probe
//! measures as D = ρ g (1 − c) L², so F = D/(1 − c), with 1 − c the fluid fraction the
//! particles fill (their volume Σ m/ρ0 over L²).
//!
//! The preset (`cases/cylinder_array_2d.json`, c = 0.1): L = 1, ρ = 1, ν = 0.1, g = 2.5e-3, so
//! U ≈ 1e-3 and Re = U L/ν ≈ 0.01 (creeping); c0 = 1 keeps the density within 1 % of ρ0
//! (the pressure varies by a few ρ g L); 40 particles per L, quintic spline at h = Δx. The
//! slowest mode relaxes as exp(−t/τ), τ ≈ L²/((1 − c) K ν) (0.45 s at c = 0.1): by the end
//! the drag and U change by less than 0.2 % per τ (checked). The cylinder's lattice is
//! anchored at centre − radius; the centre is chosen so that it coincides with the fluid's,
//! and the fluid and wall sites then meet as the circle's staircase: the particles fill
//! 1 − c of the cell to within 0.1 %. (When the wall carved the fluid within half a spacing of
//! its surface, a gap of up to two spacings opened there and F/(μU) came out 15 % low at 40
//! and 12 % low at 80 particles per L.)

use serde_json::Value;
use sph_engine::Frame;
use sph_proto::{ProbeReading, ProbesRecord};
use sph_runner::{self as runner, Observer, ObserverError};
use sph_validation::preset_json;

/// The case's parameters (the preset's).
const L: f64 = 1.0;
const NU: f64 = 0.1;
const RHO: f64 = 1.0;

/// The superficial velocity (1/L²) Σ u_x m/ρ over the fluid, and the x drag probe samples.
#[derive(Default)]
struct Flow {
    superficial: Vec<(f64, f64)>,
    drag: Vec<(f64, f64)>,
}

fn superficial_velocity(f: &Frame) -> f64 {
    f.v.iter()
        .zip(f.m.iter().zip(f.rho.iter()))
        .map(|(v, (m, rho))| v[0] * m / rho)
        .sum::<f64>()
        / (L * L)
}

impl Observer for Flow {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.superficial.push((f.t, superficial_velocity(f)));
        Ok(())
    }

    fn on_probes(&mut self, r: &ProbesRecord) -> Result<(), ObserverError> {
        for s in r.samples.iter().filter(|s| s.name == "drag") {
            match &s.reading {
                ProbeReading::Force { force, .. } => self.drag.push((r.t, force.x)),
                other => panic!("not a force reading: {other:?}"),
            }
        }
        Ok(())
    }
}

/// The preset with a cylinder of solid fraction `c` (its centre chosen so that the cylinder's
/// lattice, anchored at centre − radius, coincides with the fluid's).
fn case(c: f64, end: f64, spacing: f64) -> Value {
    let mut case = preset_json("cylinder_array_2d");
    case["particles"][0]["spacing"] = spacing.into();
    case["particles"][1]["spacing"] = spacing.into();
    let radius = (c / std::f64::consts::PI).sqrt() * L;
    let centre = radius + (0.5 * (L - 2.0 * radius) / spacing).floor() * spacing;
    let sphere = serde_json::json!({ "centre": [centre, centre], "radius": radius });
    case["particles"][0]["region"]["difference"][1]["sphere"] = sphere.clone();
    case["particles"][1]["region"]["sphere"] = sphere;
    case["output"]["probes"][0]["force"]["centre"] = serde_json::json!([centre, centre]);
    case["time"]["end"] = end.into();
    case
}

/// The last value of a series, and its relative change over the last `span` of time.
fn last_and_change(series: &[(f64, f64)], span: f64) -> (f64, f64) {
    let &(t1, v1) = series.last().unwrap();
    let &(_, v0) = series
        .iter()
        .rev()
        .find(|(t, _)| *t <= t1 - span * (1.0 - 1e-9))
        .unwrap();
    (v1, (v1 - v0) / v1)
}

/// Runs solid fraction `c` to `end` and returns F/(μU), printing the figures.
fn measured_drag_coefficient(c: f64, end: f64, tau: f64, spacing: f64) -> f64 {
    let json = case(c, end, spacing);
    let case = sph_proto::parse_case(&json.to_string(), &Default::default()).unwrap();
    let g = case.physics.gravity.as_ref().expect("a body force")[0];
    let mut flow = Flow::default();
    let started = std::time::Instant::now();
    let s = runner::run(&case, &mut flow).unwrap();
    let fluid_volume: f64 = s.final_frame.m.iter().sum::<f64>() / RHO;
    let filled = 1.0 - fluid_volume / (L * L);
    let (drag, drag_change) = last_and_change(&flow.drag, tau);
    let (u, u_change) = last_and_change(&flow.superficial, tau);
    let re = u * L / NU;
    let force = drag / (1.0 - filled);
    let k = force / (RHO * NU * u);
    let rho_spread = s
        .final_frame
        .rho
        .iter()
        .map(|r| (r - RHO).abs() / RHO)
        .fold(0.0, f64::max);
    println!(
        "c = {c} (lattice: {filled:.4}), {} fluid + {} wall particles, {} steps in {:.1} s: \
         drag {drag:.5e} (ρ g (1 − c) L² = {:.5e}), U = {u:.5e}, Re = {re:.2e}, \
         F/(μU) = {k:.3}; change over the last τ = {tau} s: drag {:+.2e}, U {:+.2e}; \
         max |ρ − ρ0|/ρ0 = {rho_spread:.2e}",
        s.particles,
        s.wall_particles,
        s.steps,
        started.elapsed().as_secs_f64(),
        RHO * g * fluid_volume,
        drag_change,
        u_change,
    );
    assert!(re < 0.05, "not creeping: Re = {re}");
    assert!(
        drag_change.abs() < 2e-3 && u_change.abs() < 2e-3,
        "not steady: drag {drag_change:+e}, U {u_change:+e} over the last τ"
    );
    assert!(rho_spread < 0.01, "density off ρ0 by {rho_spread}");
    // The fluid's momentum balance: the probe's drag carries the body force on the fluid.
    let balance = drag / (RHO * g * fluid_volume) - 1.0;
    assert!(
        balance.abs() < 0.01,
        "drag off the body force by {balance:+e}"
    );
    k
}

fn check(c: f64, end: f64, tau: f64, spacing: f64, reference: f64) {
    let k = measured_drag_coefficient(c, end, tau, spacing);
    let err = k / reference - 1.0;
    println!(
        "c = {c}: F/(μU) = {k:.3} against Sangani & Acrivos {reference}: {:+.2} % (bar 5 %)",
        100.0 * err
    );
    assert!(err.abs() <= 0.05, "F/(μU) off by {:+.2} %", 100.0 * err);
}

#[test]
fn cylinder_array_drag_at_solid_fraction_0_1() {
    check(0.1, 4.0, 0.45, 0.025, 24.83);
}

#[test]
fn cylinder_array_drag_at_solid_fraction_0_2() {
    check(0.2, 3.0, 0.25, 0.025, 51.53);
}

/// The resolution study (80 particles per L; about 3 minutes on the 2 shared cores here):
/// `cargo test --release -p sph-validation --test cylinder_array -- --ignored`.
#[test]
#[ignore]
fn cylinder_array_drag_at_solid_fraction_0_1_at_twice_the_resolution() {
    check(0.1, 4.0, 0.45, 0.0125, 24.83);
}
