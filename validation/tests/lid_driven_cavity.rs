//! The lid-driven cavity at Re = 100 against Ghia, Ghia & Shin (1982) (issue #4).

use sph_validation::preset_case;

use sph_engine::reference::ghia::LidDrivenCavity;
use sph_engine::Frame;
use sph_runner::reference::{case_reference, CaseReference};
use sph_runner::{self as runner, Observer, ObserverError};

/// Sums the centre-line velocity at Ghia's points over the frames from `from` on.
struct SteadyAverage {
    cavity: LidDrivenCavity,
    from: f64,
    sums: Vec<f64>,
    ghia: Vec<(f64, f64)>,
    frames: usize,
    leaked: Option<[f64; 3]>,
}

impl Observer for SteadyAverage {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        // No fluid particle ever crosses a wall: every one stays in the unit square.
        if let Some(x) =
            f.x.iter()
                .find(|x| !(0.0..=1.0).contains(&x[0]) || !(0.0..=1.0).contains(&x[1]))
        {
            self.leaked = Some(*x);
        }
        if f.t < self.from - 1e-9 {
            return Ok(());
        }
        let points = self.cavity.at_ghia_points(f);
        if self.sums.is_empty() {
            self.sums = vec![0.0; points.len()];
            self.ghia = points.iter().map(|p| (p.y, p.ghia)).collect();
        }
        for (s, p) in self.sums.iter_mut().zip(&points) {
            *s += p.u;
        }
        self.frames += 1;
        Ok(())
    }
}

/// Ghia's solution is steady; the weakly compressible run carries acoustic noise of a few
/// per cent of U (c0 = 10 U) on top of its steady state, so the centre line is averaged over
/// the frames of t = 6 to 10 (nine frames, 0.5 apart, after the spin-up: the error of single
/// frames has stopped falling by t = 6). The bar is the issue's: every tabulated point within
/// 0.05 U.
#[test]
fn the_centre_line_matches_ghia_at_steady_state() {
    let case = preset_case("lid_driven_cavity_2d");
    let Some(CaseReference::LidDrivenCavity(cavity)) = case_reference(&case) else {
        panic!("the preset declares the cavity reference");
    };
    let mut avg = SteadyAverage {
        cavity,
        from: 6.0,
        sums: Vec::new(),
        ghia: Vec::new(),
        frames: 0,
        leaked: None,
    };
    runner::run(&case, &mut avg).unwrap();
    assert_eq!(avg.leaked, None, "a fluid particle left the cavity");
    assert_eq!(avg.frames, 9);
    let mut worst: f64 = 0.0;
    for (s, (y, ghia)) in avg.sums.iter().zip(&avg.ghia) {
        let u = s / avg.frames as f64;
        println!("y/L = {y:.4}: SPH u/U = {u:+.4}, Ghia {ghia:+.4}");
        worst = worst.max((u - ghia).abs());
    }
    println!("lid_driven_cavity_2d: largest |u − u_Ghia| = {worst:.4} U (t = 6..10 average)");
    assert!(avg.ghia.len() >= 10, "Ghia's points {:?}", avg.ghia);
    assert!(worst <= 0.05, "centre line off Ghia by {worst:.4} U");
}
