//! A warm pool changes who runs which task and when, never the results: a dam break stepped on
//! two threads with the pollers running ends bit-identical to one thread without them, and the
//! run ends (the pollers neither deadlock the job nor outlive the guard's pool use).

use sph_runner::{run_steps, Quiet, WarmPool};

/// The 2-D dam break preset at a coarse spacing, 120 steps: wall states, pair forces, the grid
/// and the integrator all take their parallel passes.
fn dam_break() -> sph_proto::Case {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/dam_break_2d.json");
    let json = std::fs::read_to_string(path).unwrap();
    let mut case: serde_json::Value = serde_json::from_str(&json).unwrap();
    case["particles"][0]["spacing"] = serde_json::json!(0.05);
    sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap()
}

fn final_frame(threads: usize, warm: bool) -> sph_engine::Frame<'static> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let _warm = warm.then(WarmPool::start);
        run_steps(&dam_break(), &mut Quiet, Some(120))
            .unwrap()
            .final_frame
    })
}

#[test]
fn a_warm_pool_gives_the_same_results() {
    let cold = final_frame(1, false);
    for _ in 0..3 {
        let warm = final_frame(2, true);
        assert_eq!(warm.step, 120);
        assert_eq!(warm.x, cold.x);
        assert_eq!(warm.v, cold.v);
        assert_eq!(warm.rho, cold.rho);
        assert_eq!(warm.p, cold.p);
    }
}
