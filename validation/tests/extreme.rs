//! Toro's hard Riemann problems (Toro 2009, Table 4.1) on the same scheme as the Sod preset:
//! density and pressure stay positive and finite (the engine stops a run otherwise), the L1
//! errors are reported, and where a shock runs right its position is within 3 h of the exact
//! one (issue #6).

use sph_validation::preset_case;

use sph_runner::{self as runner, Quiet};

fn run(name: &str) -> runner::RunSummary {
    runner::run(&preset_case(&format!("extreme/{name}")), &mut Quiet).unwrap()
}

fn positive(s: &runner::RunSummary) {
    let f = &s.final_frame;
    assert!(f.rho.iter().all(|r| r.is_finite() && *r > 0.0));
    assert!(f.p.iter().all(|p| p.is_finite() && *p > 0.0));
}

#[test]
fn toro_2_near_vacuum_stays_positive() {
    let s = run("toro_2");
    positive(&s);
    let e = s.shock_tube.unwrap();
    println!(
        "Toro 2 (123): L1 ρ {:.5}, v {:.5}, P {:.5}",
        e.l1_density, e.l1_velocity, e.l1_pressure
    );
    // The star density is 0.02185: the particle nearest the centre must have emptied out to
    // well below the initial 1 (SPH cannot resolve the star region itself: too few particles).
    let f = &s.final_frame;
    let nearest = (0..f.x.len())
        .min_by(|&a, &b| f.x[a][0].abs().total_cmp(&f.x[b][0].abs()))
        .unwrap();
    println!(
        "Toro 2: particle nearest the centre at x = {:.4}, ρ = {:.4}",
        f.x[nearest][0], f.rho[nearest]
    );
    assert!(
        f.rho[nearest] < 0.2,
        "the near-vacuum did not form: ρ = {}",
        f.rho[nearest]
    );
}

#[test]
fn toro_3_left_blast_places_the_shock_within_3h() {
    let s = run("toro_3");
    positive(&s);
    let e = s.shock_tube.unwrap();
    let (x, xe) = (e.shock_position.unwrap(), e.exact_shock_position.unwrap());
    let f = &s.final_frame;
    let near = (0..f.x.len())
        .min_by(|&a, &b| (f.x[a][0] - xe).abs().total_cmp(&(f.x[b][0] - xe).abs()))
        .unwrap();
    println!(
        "Toro 3: L1 ρ {:.5}; shock at {x:.4}, exact {xe:.4}, h {:.4}",
        e.l1_density, f.h[near]
    );
    assert!(
        (x - xe).abs() <= 3.0 * f.h[near],
        "shock at {x}, exact {xe}"
    );
}

#[test]
fn toro_4_right_blast_stays_positive() {
    let s = run("toro_4");
    positive(&s);
    let e = s.shock_tube.unwrap();
    println!(
        "Toro 4: L1 ρ {:.5}, v {:.5}, P {:.5}",
        e.l1_density, e.l1_velocity, e.l1_pressure
    );
    assert!(
        s.energy_drift().abs() < 1e-2,
        "energy drift {}",
        s.energy_drift()
    );
}
