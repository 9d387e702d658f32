//! Plane Poiseuille and Couette flow (issue #4) started from rest, with Morris et al. (1997)'s
//! parameters, against the series solutions: the velocity profile, binned across the channel
//! and averaged along it, within 2 % of the steady peak speed at a transient time and at steady
//! state. No fluid particle may cross a plate.
//!
//! The bar is the issue's: 2 % of the steady peak speed (F L²/(8ν), or V0) in every slab of one
//! lattice row. What it has to absorb, measured at 32 particles across: Morris' laplacian with
//! its 0.01 h̄² softening is 0.6 % weak on the lattice (quintic spline, h = Δx; the lattice sum
//! without the softening is within 0.1 %), so the steady parabola runs 0.6–0.8 % fast — a
//! linear (Couette) profile has no curvature to bias and is within 0.02 %; Adami's no-slip
//! velocity leaves a slip of about 0.2 % of the peak at the first row; at the transient time the
//! profiles are within 0.2 %. (The Wendland C2 kernel at its default η = 1.3 has a 3.7 % weak
//! lattice laplacian and misses the bar: 4.0 % on Poiseuille.) The other checks: the transient
//! sample is mid-way (centre line at 50–70 % of steady), the end is steady (the slowest mode
//! below 0.1 % of the peak), and the liquid stays weakly compressible (ρ within 0.1 % of ρ0;
//! c0 = 0.01 m/s gives (v/c0)² ~ 1e-5). Each test prints its figures.

use sph_validation::preset_json;

use std::time::Instant;

use serde_json::Value;
use sph_engine::reference::channel_flow::{ChannelDrive, ChannelFlow, ChannelProfileErrors};
use sph_engine::Frame;
use sph_proto::DiagnosticsRecord;
use sph_runner::{self as runner, Observer, ObserverError, RunSummary};

fn parse(case: &Value) -> sph_proto::Case {
    sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap()
}

/// The channel a case declares: drive, width and cross axis from its reference, ν from its
/// Morris viscosity, the plate at rest at the lower face of its fluid block (the wall blocks
/// lie outside the fluid, the plates' surfaces half a spacing beyond the last fluid rows).
fn channel(case: &sph_proto::Case) -> ChannelFlow {
    let (drive, width, axis) = match case.reference {
        Some(sph_proto::Reference::Poiseuille(sph_proto::PoiseuilleSpec {
            body_force,
            width,
            axis,
        })) => (ChannelDrive::Poiseuille { body_force }, width, axis),
        Some(sph_proto::Reference::Couette(sph_proto::CouetteSpec {
            wall_velocity,
            width,
            axis,
        })) => (ChannelDrive::Couette { wall_velocity }, width, axis),
        _ => panic!("not a channel flow"),
    };
    let sph_proto::PhysicalViscositySpec::Morris1997 { nu } = case.physics.physical_viscosity
    else {
        panic!("no physical viscosity");
    };
    assert_eq!(case.dimension, 2);
    let fluid: Vec<_> = case
        .blocks
        .iter()
        .filter(|b| b.kind == sph_proto::BlockKindSpec::Fluid)
        .collect();
    assert_eq!(fluid.len(), 1);
    let (lo, hi) = (fluid[0].min[axis], fluid[0].max[axis]);
    assert!(
        (hi - lo - width).abs() < 1e-9 * width,
        "fluid fills the channel"
    );
    ChannelFlow {
        drive,
        nu,
        width,
        lower_plate: lo,
        axis,
        flow_axis: 1 - axis,
    }
}

/// Checks every frame for particles beyond a plate, and keeps the profile errors of the first
/// frame at or after `transient_at`.
struct Profiles {
    flow: ChannelFlow,
    slabs: usize,
    transient_at: f64,
    transient: Option<ChannelProfileErrors>,
    frames: usize,
    dt: (f64, f64),
}

impl Observer for Profiles {
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames += 1;
        let l = self.flow.width;
        for (i, x) in f.x.iter().enumerate() {
            let y = self.flow.distance(x);
            assert!(
                (0.0..=l).contains(&y),
                "fluid particle {i} crossed a plate at t = {}: y = {y:e}",
                f.t
            );
        }
        if self.transient.is_none() && f.t >= self.transient_at * (1.0 - 1e-9) {
            self.transient = Some(self.flow.errors(f, self.slabs));
        }
        Ok(())
    }

    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        if d.step > 0 {
            self.dt = (self.dt.0.min(d.dt), self.dt.1.max(d.dt));
        }
        Ok(())
    }
}

struct Outcome {
    flow: ChannelFlow,
    summary: RunSummary,
    transient: ChannelProfileErrors,
    steady: ChannelProfileErrors,
    seconds: f64,
    dt: (f64, f64),
    frames: usize,
}

/// Runs `case`, checking for crossings every `frame_interval`, with the transient profile at
/// `transient_at` and the steady one at the end, in one slab per lattice row.
fn run(mut case: Value, transient_at: f64, frame_interval: f64) -> Outcome {
    case["output"]["frame_interval"] = frame_interval.into();
    let case = parse(&case);
    let flow = channel(&case);
    let spacing = case.blocks[0].spacing;
    let slabs = (flow.width / spacing).round() as usize;
    let mut obs = Profiles {
        flow,
        slabs,
        transient_at,
        transient: None,
        frames: 0,
        dt: (f64::INFINITY, 0.0),
    };
    let started = Instant::now();
    let summary = runner::run(&case, &mut obs).unwrap();
    let seconds = started.elapsed().as_secs_f64();
    let steady = flow.errors(&summary.final_frame, slabs);
    Outcome {
        flow,
        transient: obs.transient.expect("a frame after the transient time"),
        steady,
        seconds,
        dt: obs.dt,
        frames: obs.frames,
        summary,
    }
}

fn report(name: &str, o: &Outcome) {
    let peak = o.flow.peak_speed();
    println!(
        "{name}: {} fluid particles, {} steps (dt {:.4e} to {:.4e} s; viscous limit 0.125 h²/ν), \
         t = {} s = {:.2} L²/ν, {:.1} s wall time, {} frames checked for crossings",
        o.summary.particles,
        o.summary.steps,
        o.dt.0,
        o.dt.1,
        o.summary.last.t,
        o.summary.last.t / o.flow.diffusion_time(),
        o.seconds,
        o.frames,
    );
    for (what, e) in [("transient", &o.transient), ("steady", &o.steady)] {
        println!(
            "  {what} t = {:.5} s (exact centre-line speed {:.3} of steady): profile error max \
             {:.4} %, rms {:.4} % of the peak {peak:.3e} m/s",
            e.t,
            e.centre,
            100.0 * e.max,
            100.0 * e.rms
        );
        println!("    y/L      v_sph/peak  v_exact/peak  error/peak");
        let n = e.bins.len();
        for (k, b) in e.bins.iter().enumerate() {
            if k % 4 == 0 || k == n - 1 {
                println!(
                    "    {:.4}   {:.5}     {:.5}       {:+.5}",
                    b.y / o.flow.width,
                    b.v / peak,
                    b.exact / peak,
                    (b.v - b.exact) / peak
                );
            }
        }
    }
}

fn check(o: &Outcome) {
    for (what, e) in [("transient", &o.transient), ("steady", &o.steady)] {
        assert_eq!(e.outside, 0, "{what}: particles beyond a plate");
        assert_eq!(
            e.bins.iter().map(|b| b.count).sum::<usize>(),
            o.summary.particles
        );
        // The bar: within 2 % of the peak velocity.
        assert!(
            e.max <= 0.02,
            "{what} profile off by {:.4} % of the peak",
            100.0 * e.max
        );
    }
    // The transient sample is mid-way: the centre line at 50–70 % of its steady speed.
    assert!(
        (0.5..=0.7).contains(&o.transient.centre),
        "{}",
        o.transient.centre
    );
    // Steady: the slowest mode has decayed below 0.1 % of the peak (amplitude ≤ 32/π³).
    let tau = o.steady.t / o.flow.diffusion_time();
    assert!(
        32.0 / std::f64::consts::PI.powi(3) * (-std::f64::consts::PI.powi(2) * tau).exp() < 1e-3
    );
    // Weakly compressible: the density stays within 0.1 % of ρ0.
    let rho = &o.summary.final_frame.rho;
    let (lo, hi) = rho
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(lo > 999.0 && hi < 1001.0, "density {lo} to {hi}");
}

#[test]
fn poiseuille_profile_matches_the_series() {
    let o = run(preset_json("poiseuille_2d"), 0.1, 0.01);
    report("poiseuille_2d", &o);
    check(&o);
}

#[test]
fn couette_profile_matches_the_series() {
    let o = run(preset_json("couette_2d"), 0.12, 0.01);
    report("couette_2d", &o);
    check(&o);
}
