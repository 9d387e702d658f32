//! The dam break (issue #4): the surge front of the 2D preset against Martin & Moyce (1952), and
//! the 3D preset running without leaks.

use sph_validation::preset_json;

use std::time::Instant;

use serde_json::Value;
use sph_engine::reference::dam_break::{DamBreak, FrontSample};
use sph_engine::Frame;
use sph_runner::{self as runner, Observer, ObserverError, RunSummary};

fn parse(case: &Value) -> sph_proto::Case {
    sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap()
}

/// The dam break a case declares: column from its reference, wall and floor at the domain's
/// lower faces (x against the wall, y up), spacing of its fluid block.
fn dam_break(case: &sph_proto::Case) -> DamBreak {
    let Some(sph_proto::Reference::DamBreak(sph_proto::DamBreakSpec {
        column_width,
        column_height,
    })) = case.reference
    else {
        panic!("not a dam break case");
    };
    let g = case.physics.gravity.as_ref().expect("gravity");
    assert!(g.iter().enumerate().all(|(k, &gk)| (k == 1) == (gk != 0.0)));
    DamBreak {
        column_width,
        column_height,
        g: -g[1],
        wall: case.domain.min[0],
        floor: case.domain.min[1],
        flow_axis: 0,
        up_axis: 1,
        spacing: case.blocks[0].spacing,
    }
}

/// Measures the front of every frame and checks that no fluid particle left the tank.
struct Fronts {
    dam: DamBreak,
    min: Vec<f64>,
    max: Vec<f64>,
    samples: Vec<FrontSample>,
    frames: usize,
}

impl Observer for Fronts {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames += 1;
        for (i, x) in f.x.iter().enumerate() {
            for k in 0..self.min.len() {
                assert!(
                    (self.min[k]..=self.max[k]).contains(&x[k]),
                    "fluid particle {i} left the tank at t = {}: {x:?}",
                    f.t
                );
            }
        }
        self.samples
            .push(self.dam.sample(f).expect("fluid on the floor"));
        Ok(())
    }
}

fn run(case: &sph_proto::Case) -> (RunSummary, Fronts, f64) {
    let mut fronts = Fronts {
        dam: dam_break(case),
        min: case.domain.min.clone(),
        max: case.domain.max.clone(),
        samples: Vec::new(),
        frames: 0,
    };
    let started = Instant::now();
    let s = runner::run(case, &mut fronts).unwrap();
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{}: {} fluid particles, {} steps to t = {}, {} frames, {wall:.1} s",
        case.name, s.particles, s.steps, s.last.t, fronts.frames
    );
    println!("     t      T    Z/a   Martin & Moyce   error");
    for f in &fronts.samples {
        match (f.reference, f.relative_error()) {
            (Some(r), Some(e)) => println!(
                "{:6.3} {:6.3} {:6.3} {:10.3} {:+13.1} %",
                f.t,
                f.t_star,
                f.z_over_a,
                r,
                100.0 * e
            ),
            _ => println!("{:6.3} {:6.3} {:6.3}          —", f.t, f.t_star, f.z_over_a),
        }
    }
    (s, fronts, wall)
}

#[test]
fn dam_break_2d_front_follows_martin_and_moyce() {
    dam_break_2d_front("f64");
}

/// The same bar with the pairs' arithmetic in f32 (docs/accuracy.md, "Precision").
#[test]
fn dam_break_2d_front_in_mixed_precision_follows_martin_and_moyce() {
    dam_break_2d_front("mixed");
}

fn dam_break_2d_front(precision: &str) {
    let mut json = preset_json("dam_break_2d");
    json["sph"]["precision"] = precision.into();
    let case = parse(&json);
    let (s, fronts, _) = run(&case);
    assert!((s.last.t - 0.6).abs() < 1e-12);
    assert_eq!(s.particles, 33 * 66);
    // The column starts at its width (the front is the edge of the liquid, not the last centre).
    assert!((fronts.samples[0].z_over_a - 1.0).abs() < 1e-9);
    // Every frame inside Martin & Moyce's measured range (T ≥ 0.832) up to the T = 2.6:
    // the bar is 15 % (issue #4). It covers the ~10 % lead of WCSPH at this resolution over the
    // experiment (the experiment's gate is not released instantly and its floor has friction)
    // and the ±0.5 Δx (~1.5 % of Z at T ≈ 1) the particle front jumps by.
    let compared: Vec<&FrontSample> = fronts
        .samples
        .iter()
        .filter(|f| f.t_star <= 2.6 && f.reference.is_some())
        .collect();
    assert!(
        compared.len() >= 6,
        "only {} frames compared",
        compared.len()
    );
    for f in compared {
        let e = f.relative_error().unwrap();
        assert!(
            e.abs() <= 0.15,
            "front Z/a = {:.3} at T = {:.3}, Martin & Moyce {:.3}: off by {:+.1} %",
            f.z_over_a,
            f.t_star,
            f.reference.unwrap(),
            100.0 * e
        );
    }
}

#[test]
fn dam_break_3d_runs_without_leaks() {
    let mut case = preset_json("dam_break_3d");
    // The preset runs to t = 0.6; the test stops at t = 0.3 (T = 1.33), past the first
    // comparison with the measurements, to stay within the CI time budget.
    case["time"]["end"] = 0.3.into();
    case["output"]["frame_interval"] = 0.05.into();
    let case = parse(&case);
    let (s, fronts, _) = run(&case);
    assert!((s.last.t - 0.3).abs() < 1e-12);
    assert_eq!(fronts.frames, 7);
    // The front has left the column and is still on the tank's floor.
    let last = fronts.samples.last().unwrap();
    assert!(last.z_over_a > 1.2 && last.z_over_a < 4.0, "{last:?}");
}
