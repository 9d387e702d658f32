//! The Taylor–Green vortex (issue #4) against the exact solution: the preset's start, and its
//! decay to t = 2, with EDAC's pressure (Ramachandran & Puri 2019) and the transport velocity
//! (Adami et al. 2013) on a jittered lattice.

use sph_validation::preset_case;

use sph_engine::reference::TaylorGreen;
use sph_engine::Frame;
use sph_runner::{self as runner, Observer, ObserverError, Quiet};

const VORTEX: TaylorGreen = TaylorGreen {
    u0: 1.0,
    reynolds: 100.0,
    period: 1.0,
    origin: [0.0, 0.0],
};

/// The vortex starts with its exact velocity and pressure (EDAC's pressure variable), so the
/// first steps follow the exact decay: no acoustic wave is launched. The SPH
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
    // EDAC takes each particle's neighbourhood mean pressure p̄_a out of its own pressure
    // gradient; that term is not antisymmetric in a and b, so momentum is not conserved to
    // round-off as with the plain pressure gradient. It vanishes on a regular lattice: on the
    // 10 %-jittered one it leaves 4.7e-7 M U by t = 0.05 (M = 1 the total mass). The bar, 1e-5
    // M U, is 0.003 % of the vortex's momentum content Σ m|v| ≈ 0.64 M U, and would catch any
    // force of the pair loop that stopped being antisymmetric (those are O(M U) here).
    assert!(s.momentum_change() < 1e-5, "{}", s.momentum_change());
    // The runner reports the same norms of the final frame, after the worst over the frames.
    let report = s.reference.expect("the preset declares its reference");
    assert_eq!(report.reference, "taylor_green");
    assert_eq!(report.errors[0].0, "worst_max_speed_relative_error");
    assert!(report.errors[0].1.abs() >= e.max_speed.abs());
    assert_eq!(report.errors[1], ("max_speed_relative_error", e.max_speed));
}

/// The largest relative error of the largest speed, and of L1(v), over the frames.
#[derive(Default)]
struct WorstFrame {
    max_speed: f64,
    l1_velocity: f64,
    frames: usize,
}

impl Observer for WorstFrame {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        let e = VORTEX.errors(f);
        println!(
            "t = {:.2}: max speed {:+.4}, L1(v) {:.4}",
            f.t, e.max_speed, e.l1_velocity
        );
        if e.max_speed.abs() > self.max_speed.abs() {
            self.max_speed = e.max_speed;
        }
        self.l1_velocity = self.l1_velocity.max(e.l1_velocity);
        self.frames += 1;
        Ok(())
    }
}

/// The bar: up to t = 2, the largest speed stays within 2 % of the exact
/// U e^{−8π² t/Re}, checked on every frame (0.1 apart). PySPH's EDAC reaches 1.75 % at this
/// resolution; the preset is that scheme (EDAC pressure with the transport velocity, quintic
/// spline, h = Δx, c0 = 10 U, p_b = ρ0 c0²).
#[test]
fn the_vortex_decays_at_the_exact_rate_to_t_2() {
    let case = preset_case("taylor_green_2d");
    assert_eq!(case.time.end, 2.0);
    let mut worst = WorstFrame::default();
    let s = runner::run(&case, &mut worst).unwrap();
    println!(
        "taylor_green_2d to t = 2: worst max-speed error {:+.4}, worst L1(v) {:.4} over {} frames",
        worst.max_speed, worst.l1_velocity, worst.frames
    );
    assert_eq!(worst.frames, 21, "t = 0, 0.1, …, 2");
    assert!(worst.max_speed.abs() < 0.02, "{}", worst.max_speed);
    // `sph run` and `sph study` report the same worst frame, first.
    let report = s.reference.expect("the preset declares its reference");
    assert_eq!(
        report.errors[0],
        ("worst_max_speed_relative_error", worst.max_speed)
    );
}
