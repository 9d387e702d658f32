//! The cost of one checkpoint at 1e6 particles: a 3D gas of 100³ fluid particles (periodic, with
//! both switches and adaptive h, so that every optional array is there) is set up and stepped
//! once; then one checkpoint is captured, encoded and written atomically (fsync included), read
//! back and restored, each timed, with its bytes. The share of a run it costs at sphd's default
//! interval (one per 60 s of wall time) is printed too.
//!
//! `cargo run --release -p sph-runner --example checkpoint_cost [-- SIDE]`

use std::time::{Duration, Instant};

use sph_engine::AnySimulation;
use sph_runner::checkpoint::{Checkpoint, CheckpointDir, Kind, StateImage};

fn case(side: usize) -> String {
    let spacing = 1.0 / side as f64;
    format!(
        r#"{{"name":"checkpoint_cost","dimension":3,
        "domain":{{"min":[0,0,0],"max":[1,1,1],"boundaries":["periodic","periodic","periodic"]}},
        "particles":[{{"box":{{"min":[0,0,0],"max":[1,1,1]}},"spacing":{spacing},"density":1.0,"pressure":1.0}}],
        "physics":{{"eos":{{"ideal_gas":{{"gamma":1.4}}}},
          "viscosity":{{"monaghan1997":{{"alpha":1.0,"beta":2.0}}}},
          "viscosity_switch":{{"morris_monaghan1997":{{"alpha_min":0.1,"decay":0.1}}}},
          "conductivity":{{"price2008":{{"alpha_u":1.0}}}},
          "conductivity_switch":{{"price2008":{{"alpha_u_min":0.0,"decay":0.1}}}}}},
        "time":{{"end":1.0}}}}"#
    )
}

fn main() {
    let side: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("SIDE is a whole number"))
        .unwrap_or(100);
    let json = case(side);
    let limits = sph_proto::Limits {
        max_particles: usize::MAX,
        ..Default::default()
    };
    let case = sph_proto::parse_case(&json, &limits).expect("the case is valid");
    let t = Instant::now();
    let mut sim = AnySimulation::new(&sph_runner::scene::scene_from_case(&case)).unwrap();
    let setup = t.elapsed();
    let t = Instant::now();
    sim.step().unwrap();
    let step = t.elapsed();
    println!(
        "{} particles (3D, both switches, adaptive h): set-up {:.2} s, one step {:.2} s",
        sim.particle_count(),
        setup.as_secs_f64(),
        step.as_secs_f64()
    );

    let tmp = std::env::temp_dir().join(format!("sph-checkpoint-cost-{}", std::process::id()));
    let dir = CheckpointDir::new(&tmp, 2);
    let t = Instant::now();
    let checkpoint = Checkpoint::capture(&mut sim, StateImage::default(), &json).unwrap();
    let capture = t.elapsed();
    let t = Instant::now();
    let written = dir.save(&checkpoint, Kind::Rolling).unwrap();
    let save = t.elapsed();
    let t = Instant::now();
    let back = Checkpoint::read(&written.path).unwrap();
    let read = t.elapsed();
    let t = Instant::now();
    back.restore_into(&mut sim, true).unwrap();
    let restore = t.elapsed();
    assert_eq!(back, checkpoint, "read back whole");
    std::fs::remove_dir_all(&tmp).unwrap();

    let mb = written.bytes as f64 / 1e6;
    let per_particle = written.bytes as f64 / sim.particle_count() as f64;
    let write = capture + save;
    println!("checkpoint      {mb:.1} MB ({per_particle:.0} B/particle)");
    println!(
        "write           {:.3} s (capture {:.3} s, encode + write + fsync + rename {:.3} s)",
        write.as_secs_f64(),
        capture.as_secs_f64(),
        save.as_secs_f64()
    );
    println!(
        "read + check    {:.3} s, restore {:.3} s",
        read.as_secs_f64(),
        restore.as_secs_f64()
    );
    let every = Duration::from_secs(60);
    println!(
        "at one checkpoint per {} s of wall time: {:.2} % of a run",
        every.as_secs(),
        100.0 * write.as_secs_f64() / (every + write).as_secs_f64()
    );
}
