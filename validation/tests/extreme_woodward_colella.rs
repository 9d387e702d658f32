//! Woodward & Colella's interacting blast waves (1984, J. Comput. Phys. 54, 115, §IV.c):
//! `cases/extreme/woodward_colella_1d.json`, ρ = 1 on [0, 1] between reflecting walls, P = 1000
//! on [0, 0.1], 0.01 on [0.1, 0.9], 100 on [0.9, 1], γ = 1.4, to t = 0.038.
//!
//! There is no exact solution; the reference is the converged high-resolution result, whose
//! density peak is ≈ 6 at x ≈ 0.78 (Woodward & Colella 1984, Fig. 2a). The bars: density and
//! pressure positive and finite in every frame, energy conserved between the walls, and the
//! peak at 0.78 ± 0.02 (10 spacings at this resolution) with a height of 6 ± 1 (the SPH peak
//! is 6.39 at 500 particles, 6.42 at 1000, 6.43 at 2000: converged to within the bar).

use sph_engine::Frame;
use sph_runner::{self as runner, Observer, ObserverError};

#[derive(Default)]
struct Positivity {
    frames: usize,
}

impl Observer for Positivity {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames += 1;
        let ok = |v: &f64| v.is_finite() && *v > 0.0;
        if f.rho.iter().all(ok) && f.p.iter().all(ok) {
            Ok(())
        } else {
            Err(format!("non-positive density or pressure at t = {}", f.t).into())
        }
    }
}

#[test]
fn the_interacting_blast_waves_reach_t_0_038_with_the_peak_near_0_78() {
    let path = format!(
        "{}/../cases/extreme/woodward_colella_1d.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let case = sph_proto::parse_case(&std::fs::read_to_string(path).unwrap(), &Default::default())
        .unwrap();
    let mut positivity = Positivity::default();
    let s = runner::run(&case, &mut positivity).unwrap();
    assert!(positivity.frames >= 11, "{} frames", positivity.frames);
    assert!((s.final_frame.t - 0.038).abs() < 1e-12);
    let f = &s.final_frame;
    let peak = (0..f.rho.len())
        .max_by(|&a, &b| f.rho[a].total_cmp(&f.rho[b]))
        .unwrap();
    let (x, rho) = (f.x[peak][0], f.rho[peak]);
    println!(
        "Woodward–Colella: {} particles, {} steps, density peak {rho:.3} at x = {x:.4} \
         (reference ≈ 6 at ≈ 0.78), energy drift {:+.2e}",
        s.particles,
        s.steps,
        s.energy_drift()
    );
    assert!((x - 0.78).abs() <= 0.02, "peak at {x}");
    assert!((rho - 6.0).abs() <= 1.0, "peak {rho}");
    // Mirror walls do no work: the total energy is conserved up to the integrator's error.
    assert!(s.energy_drift().abs() < 1e-3, "{}", s.energy_drift());
}
