//! The pairing instability (issue #6; Dehnen & Aly 2012, MNRAS 425, 1068): at η = 2 (about 50
//! neighbours in 2D) the cubic spline's Fourier transform turns negative and particles clump in
//! pairs; Wendland C2 has a positive transform and keeps them apart.
//!
//! `cases/extreme/pairing_2d.json`: a uniform gas at rest on a periodic 32×32 lattice, with the
//! positions jittered by 5 % of the spacing (a fixed pseudo-random sequence) to seed the modes.
//! The measure is the nearest-neighbour distance of every particle in units of the spacing:
//! on the lattice it is 1, and a pair that clumped has it well below ½.

use sph_engine::{AnySimulation, InitialParticles, Simulation};
use sph_runner::scene::scene_from_case;

/// The nearest-neighbour distance of every particle, minimum image on the periodic unit box.
fn nearest_neighbour_distances(x: &[[f64; 3]]) -> Vec<f64> {
    (0..x.len())
        .map(|a| {
            (0..x.len())
                .filter(|&b| b != a)
                .map(|b| {
                    (0..2)
                        .map(|k| {
                            let d = (x[a][k] - x[b][k]).abs();
                            d.min(1.0 - d).powi(2)
                        })
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// Runs the preset with `kernel`; returns the nearest-neighbour distances over the spacing.
fn run(kernel: &str) -> Vec<f64> {
    let path = format!(
        "{}/../cases/extreme/pairing_2d.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    c["sph"]["kernel"] = kernel.into();
    let case = sph_proto::parse_case(&c.to_string(), &Default::default()).unwrap();
    let spacing = case.blocks[0].spacing;
    let scene = scene_from_case(&case);
    let mut init: InitialParticles<2> = scene.particles().unwrap();
    // A fixed jitter (a 64-bit LCG) of ±5 % of the spacing on each axis.
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut jitter = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.1 * spacing
    };
    for x in &mut init.x {
        for k in 0..2 {
            x[k] += jitter();
        }
    }
    let mut sim = AnySimulation::D2(Simulation::new(scene.config::<2>().unwrap(), init).unwrap());
    while !sim.finished() {
        sim.step().unwrap();
    }
    let f = sim.frame();
    nearest_neighbour_distances(&f.x)
        .into_iter()
        .map(|d| d / spacing)
        .collect()
}

fn stats(name: &str, d: &[f64]) -> (f64, f64) {
    let min = d.iter().copied().fold(f64::INFINITY, f64::min);
    let paired = d.iter().filter(|&&x| x < 0.5).count() as f64 / d.len() as f64;
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    println!(
        "{name}: nearest-neighbour distance / spacing: min {min:.3}, mean {mean:.3}, \
         fraction below 0.5: {:.1} %",
        100.0 * paired
    );
    (min, paired)
}

#[test]
fn at_eta_2_the_cubic_spline_pairs_and_wendland_c2_does_not() {
    let (cubic_min, cubic_paired) = stats("cubic spline, η = 2", &run("cubic_spline"));
    let (wendland_min, wendland_paired) = stats("Wendland C2, η = 2", &run("wendland_c2"));
    // Clumping: a sizeable share of the cubic's particles sit closer than half a spacing.
    assert!(cubic_paired > 0.1, "cubic: {cubic_paired}");
    // Wendland C2 keeps every particle more than half a spacing from its nearest neighbour.
    assert_eq!(wendland_paired, 0.0, "Wendland C2: {wendland_paired}");
    assert!(wendland_min > 0.5 && wendland_min > 2.0 * cubic_min);
}
