//! Moving walls (`particles[i].motion`): at every recorded frame a translating wall's particles
//! are at `x0 + d(t)` and a rotating one's at `R(θ(t))(x0 − c) + c`, with the motion's
//! derivative as their velocity (sinusoids and tables); `/boundary` is given at every frame;
//! the piston case runs a short time stable.

use std::f64::consts::PI;

use serde_json::{json, Value};
use sph_engine::Frame;
use sph_runner::{run, Observer, ObserverError};

/// Preset `name` with its end time and frame interval replaced and `edit` applied.
fn case(
    name: &str,
    end: f64,
    frame_interval: f64,
    edit: impl FnOnce(&mut Value),
) -> sph_proto::Case {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut c: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    c["time"]["end"] = json!(end);
    c["output"]["frame_interval"] = json!(frame_interval);
    edit(&mut c);
    sph_proto::parse_case(&c.to_string(), &Default::default()).unwrap()
}

/// The fluid frames and the wall frames of a run.
#[derive(Default)]
struct Collect {
    frames: Vec<Frame<'static>>,
    walls: Vec<Frame<'static>>,
}

impl Observer for Collect {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames.push(f.to_owned_frame());
        Ok(())
    }
    fn on_boundary(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.walls.push(f.to_owned_frame());
        Ok(())
    }
}

fn collect(case: &sph_proto::Case) -> Collect {
    let mut out = Collect::default();
    run(case, &mut out).unwrap();
    out
}

/// The lattice sites of a 2D box from `min`, `nx` sites along x (x fastest), `count` in all.
fn sites(min: [f64; 2], spacing: f64, nx: usize, count: usize) -> Vec<[f64; 2]> {
    (0..count)
        .map(|k| {
            let (i, j) = (k % nx, k / nx);
            [
                min[0] + (i as f64 + 0.5) * spacing,
                min[1] + (j as f64 + 0.5) * spacing,
            ]
        })
        .collect()
}

/// Asserts that the first `x0.len()` walls of every wall frame are at `place(t, x0)`, moving
/// at its velocity, and that the walls were given with every fluid frame until the first one
/// at or after `held_from`, when they stop moving (`f64::INFINITY`: they never stop).
#[track_caller]
fn assert_walls_follow(
    out: &Collect,
    held_from: f64,
    x0: &[[f64; 2]],
    place: impl Fn(f64, [f64; 2]) -> ([f64; 2], [f64; 2]),
) {
    assert!(out.frames.len() >= 5, "{} frames", out.frames.len());
    let times: Vec<f64> = out.walls.iter().map(|f| f.t).collect();
    let frame_times: Vec<f64> = out
        .frames
        .iter()
        .enumerate()
        .filter(|(k, _)| *k == 0 || out.frames[k - 1].t < held_from)
        .map(|(_, f)| f.t)
        .collect();
    assert_eq!(
        times, frame_times,
        "a moving wall is given with every frame"
    );
    for f in &out.walls {
        for (k, &x0) in x0.iter().enumerate() {
            let (x, v) = place(f.t, x0);
            for a in 0..2 {
                assert!(
                    (f.x[k][a] - x[a]).abs() < 1e-12,
                    "t = {}: wall {k} at {:?}, expected {x:?}",
                    f.t,
                    f.x[k]
                );
                assert!(
                    (f.v[k][a] - v[a]).abs() < 1e-12,
                    "t = {}: wall {k} moves at {:?}, expected {v:?}",
                    f.t,
                    f.v[k]
                );
            }
        }
    }
}

/// The piston's particles: its box [0.02, 0.08] × [0, 0.3] at 0.01, the first wall block.
fn piston_sites() -> Vec<[f64; 2]> {
    sites([0.02, 0.0], 0.01, 6, 6 * 30)
}

#[test]
fn a_sinusoidal_piston_is_at_x0_plus_d_at_every_frame() {
    let (a, f, phase) = (0.007, 1.3536, 0.4);
    let c = case("piston_wave_maker_2d", 0.06, 0.01, |c| {
        c["particles"][1]["motion"]["translation"]["sine"]["phase"] = json!(phase);
    });
    let out = collect(&c);
    let w = 2.0 * PI * f;
    assert_walls_follow(&out, f64::INFINITY, &piston_sites(), |t, x0| {
        let d = a * (w * t + phase).sin();
        ([x0[0] + d, x0[1]], [a * w * (w * t + phase).cos(), 0.0])
    });
}

#[test]
fn a_tabulated_translation_is_interpolated_linearly() {
    // Up 1 cm/s along x and 0.5 cm/s down y until t = 0.03, then back along x, then held.
    let c = case("piston_wave_maker_2d", 0.07, 0.01, |c| {
        c["particles"][1]["motion"] = json!({"translation": {"table": {
            "times": [0.0, 0.03, 0.05],
            "positions": [[0.0, 0.0], [3e-4, -1.5e-4], [1e-4, -1.5e-4]]
        }}});
    });
    let out = collect(&c);
    assert_walls_follow(&out, 0.05, &piston_sites(), |t, x0| {
        let (d, v) = if t < 0.03 {
            ([0.01 * t, -0.005 * t], [0.01, -0.005])
        } else if t < 0.05 {
            ([3e-4 - 0.01 * (t - 0.03), -1.5e-4], [-0.01, 0.0])
        } else {
            ([1e-4, -1.5e-4], [0.0, 0.0])
        };
        ([x0[0] + d[0], x0[1] + d[1]], v)
    });
}

/// The paddle's particles: its box [0.58, 0.64] × [0, 0.5] at 0.01, the first wall block.
fn paddle_sites() -> Vec<[f64; 2]> {
    sites([0.58, 0.0], 0.01, 6, 6 * 50)
}

/// `R(θ)(x0 − c) + c` and its velocity `θ' ẑ × (x − c)`.
fn turned(c: [f64; 2], theta: f64, omega: f64, x0: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let (s, cs) = theta.sin_cos();
    let r = [x0[0] - c[0], x0[1] - c[1]];
    let r = [cs * r[0] - s * r[1], s * r[0] + cs * r[1]];
    ([c[0] + r[0], c[1] + r[1]], [-omega * r[1], omega * r[0]])
}

#[test]
fn a_rotating_paddle_is_at_r_theta_x0_at_every_frame() {
    let (a, f) = (0.25, 0.8);
    let out = collect(&case("rotating_paddle_2d", 0.06, 0.01, |_| {}));
    let w = 2.0 * PI * f;
    assert_walls_follow(&out, f64::INFINITY, &paddle_sites(), |t, x0| {
        turned([0.61, 0.0], a * (w * t).sin(), a * w * (w * t).cos(), x0)
    });
}

#[test]
fn a_tabulated_rotation_with_a_translation_carries_its_centre() {
    let c = case("rotating_paddle_2d", 0.05, 0.01, |c| {
        c["particles"][2]["motion"] = json!({
            "rotation": {"centre": [0.61, 0.0], "angle": {"table": {
                "times": [0.0, 0.04], "angles": [0.0, 0.02]
            }}},
            "translation": {"sine": {"amplitude": [0.001, 0.0], "frequency": 2.0}}
        });
    });
    let out = collect(&c);
    let w = 4.0 * PI;
    assert_walls_follow(&out, f64::INFINITY, &paddle_sites(), |t, x0| {
        let (theta, omega) = if t < 0.04 {
            (0.5 * t, 0.5)
        } else {
            (0.02, 0.0)
        };
        let (x, v) = turned([0.61, 0.0], theta, omega, x0);
        let (d, u) = (0.001 * (w * t).sin(), 0.001 * w * (w * t).cos());
        ([x[0] + d, x[1]], [v[0] + u, v[1]])
    });
}

#[test]
fn the_piston_runs_stable_and_pushes_a_wave() {
    // A quarter period of the piston's stroke forward, at twice the spacing: the water ahead of it rises.
    let c = case("piston_wave_maker_2d", 0.2, 0.05, |c| {
        for b in c["particles"].as_array_mut().unwrap() {
            b["spacing"] = json!(0.02);
        }
    });
    let out = collect(&c);
    let last = out.frames.last().unwrap();
    assert!((last.t - 0.2).abs() < 1e-12);
    let speed = last.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
    assert!(speed < 0.5, "fastest fluid particle {speed} m/s");
    // The surface next to the piston stands above the still level 0.2 m; far away it does not.
    let top = |from: f64, to: f64| {
        last.x
            .iter()
            .filter(|x| x[0] > from && x[0] < to)
            .map(|x| x[1])
            .fold(f64::MIN, f64::max)
    };
    let (near, far) = (top(0.08, 0.2), top(2.0, 2.4));
    assert!(
        near > far + 0.003,
        "surface {near} by the piston, {far} far from it"
    );
    for x in last.x.iter() {
        assert!(
            x[0] > 0.0 && x[0] < 2.5 && x[1] > 0.0 && x[1] < 0.35,
            "{x:?} left the flume"
        );
    }
}
