//! The Taylor–Green vortex (issue #4): the preset's start against the exact solution, with the
//! transport-velocity formulation (Adami et al. 2013).

mod common;

use common::preset_case;

use sph_engine::reference::TaylorGreen;
use sph_runner::{self as runner, Quiet};

const VORTEX: TaylorGreen = TaylorGreen {
    u0: 1.0,
    reynolds: 100.0,
    period: 1.0,
    origin: [0.0, 0.0],
};

/// The vortex starts with its exact velocity and pressure (the pressure through the Tait
/// density), so the first steps follow the exact decay: no acoustic wave is launched. The SPH
/// pressure gradient of the 50 × 50 lattice with the quintic kernel at h = dx is 3 % off the
/// exact one (its smoothing of the cos 4πx pressure modes; measured on the first step), so by
/// t = 0.05 the velocity may be off by about 0.03 × |a| t = 0.03 × πU²/L × 0.05 ≈ 0.5 % of U:
/// the bar is 1 %, twice that.
#[test]
fn the_vortex_starts_on_the_exact_decay() {
    let mut case = preset_case("taylor_green_2d");
    case.time.end = 0.05;
    let s = runner::run(&case, &mut Quiet).unwrap();
    let e = VORTEX.errors(&s.final_frame);
    println!(
        "taylor_green_2d at t = 0.05: max speed {:+.4}, L1(v) {:.4} of U e^(bt)",
        e.max_speed, e.l1_velocity
    );
    assert!(e.max_speed.abs() < 0.01, "max speed off by {}", e.max_speed);
    assert!(e.l1_velocity < 0.01, "L1 of the velocity {}", e.l1_velocity);
    // The transport-velocity stress is antisymmetric in a and b: momentum stays zero in the
    // periodic box up to round-off (|P| of 2500 particles of mass 4e-4 at speeds ≤ 1).
    assert!(s.momentum_change() < 1e-12, "{}", s.momentum_change());
    // The runner reports the same norms, the max-speed error first.
    let report = s.reference.expect("the preset declares its reference");
    assert_eq!(report.reference, "taylor_green");
    assert_eq!(report.errors[0], ("max_speed_relative_error", e.max_speed));
}
