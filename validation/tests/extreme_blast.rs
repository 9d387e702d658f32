//! Point explosion and implosion presets (issue #6): Sedov–Taylor in 2D and 3D against the
//! similarity solution (ξ0 computed for γ in `engine/src/reference/sedov.rs`), and Noh's
//! implosion in 2D.

use sph_validation::{preset_case, reference_error as error};

use sph_runner::{self as runner, Quiet};

fn run(name: &str) -> runner::RunSummary {
    runner::run(&preset_case(&format!("extreme/{name}")), &mut Quiet).unwrap()
}

fn positive(s: &runner::RunSummary) {
    let f = &s.final_frame;
    assert!(f.rho.iter().all(|r| r.is_finite() && *r > 0.0));
    assert!(f.p.iter().all(|p| p.is_finite() && *p >= 0.0));
}

/// The shock radius is the peak of the density binned in shells half a spacing wide, so it is
/// quantised to ±¼ spacing (0.7 % of R in 2D, 1.2 % in 3D); the smoothing of the front over
/// ~h moves the peak inwards by a fraction of h. Issue #6's bar, 3 %, leaves room for both.
fn sedov(name: &str) {
    let s = run(name);
    positive(&s);
    let (err, r, exact, l1) = (
        error(&s, "shock_radius_relative_error"),
        error(&s, "shock_radius"),
        error(&s, "exact_shock_radius"),
        error(&s, "l1_density"),
    );
    println!(
        "{name}: {} particles, shock at R = {r:.4} (exact {exact:.4}, {:+.2} %), L1(ρ)/ρ0 {l1:.4}, \
         energy drift {:+.2e}",
        s.particles,
        100.0 * err,
        s.energy_drift()
    );
    assert!(err.abs() <= 0.03, "{name}: shock radius off by {err}");
    // The scheme conserves energy; what it loses is time-integration error (< 1 %).
    assert!(s.energy_drift().abs() < 1e-2, "{}", s.energy_drift());
}

#[test]
fn sedov_2d_shock_radius_within_3_percent() {
    sedov("sedov_2d");
}

#[test]
fn sedov_3d_shock_radius_within_3_percent() {
    sedov("sedov_3d");
}

#[test]
fn noh_2d_plateau_within_10_percent_of_16() {
    // A quarter of the plane with mirror walls on the axes (the lattice is symmetric, so the
    // mirror ghosts are exactly the missing quadrants); at t = 0.3 the shock is at r = 0.1.
    let s = run("noh_2d");
    positive(&s);
    let (err, plateau, deficit, l1) = (
        error(&s, "plateau_relative_error"),
        error(&s, "plateau_density"),
        error(&s, "central_density_deficit"),
        error(&s, "l1_density"),
    );
    println!(
        "noh_2d: plateau ρ = {plateau:.3} (exact 16, {:+.2} %), wall heating: density within \
         0.1 R short of 16 by {:.1} %, L1(ρ)/16 {l1:.4}",
        100.0 * err,
        100.0 * deficit
    );
    assert!(err.abs() <= 0.10, "plateau {plateau}");
    // Wall heating is expected (Noh 1987) and is reported; it must not be a density excess.
    assert!(deficit > 0.0 && deficit < 1.0, "deficit {deficit}");
}
