//! `sph bench`: whole-case throughput. Each size runs as a child `sph --json run --steps N`
//! process (as `sph study` runs its variants), so the peak RSS it reports is that run's alone.
//!
//! A case is a preset name or a case file, scaled to a target particle count (fluid plus
//! boundary particles, as PySPH counts them) by refining every spacing. Without a case, the
//! default suite of issue #5 runs (`--quick`: smaller sizes).

use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::Value;

use super::child::run_json;
use super::Failure;

/// The presets the suite uses, built in so `sph bench` runs from any directory.
const PRESETS: [(&str, &str); 4] = [
    ("sod_1d", include_str!("../../../cases/sod_1d.json")),
    ("sod_3d", include_str!("../../../cases/sod_3d.json")),
    (
        "dam_break_2d",
        include_str!("../../../cases/dam_break_2d.json"),
    ),
    (
        "dam_break_3d",
        include_str!("../../../cases/dam_break_3d.json"),
    ),
];

/// The default suite: preset and target particle counts (fluid + boundary).
const SUITE: [(&str, &[f64]); 4] = [
    ("sod_1d", &[1e3, 1e4, 1e5]),
    ("sod_3d", &[1e5, 1e6]),
    ("dam_break_2d", &[4e3, 1e5, 1e6]),
    ("dam_break_3d", &[1e5, 1e6]),
];

/// `--quick`: the same cases at sizes that run in seconds.
const QUICK: [(&str, &[f64]); 4] = [
    ("sod_1d", &[1e3, 1e4]),
    ("sod_3d", &[2e4]),
    ("dam_break_2d", &[4e3, 2e4]),
    ("dam_break_3d", &[2e4]),
];

/// Particle-steps a size runs for when `--steps` is not given: enough for a stable rate,
/// bounded to [10, 2000] steps (`--quick`: a tenth).
const WORK: f64 = 2e7;

/// `sph bench`'s arguments: what to benchmark and how.
#[derive(Debug, Clone, Args)]
pub struct BenchArgs {
    /// A preset (sod_1d, sod_3d, dam_break_2d, dam_break_3d) or a case file; default: the
    /// suite (sod_1d 1e3–1e5, sod_3d 1e5–1e6, dam_break_2d 4e3–1e6, dam_break_3d 1e5–1e6).
    pub case: Option<String>,
    /// Target particle counts, fluid + boundary (the spacing is refined to reach them);
    /// default: the suite's sizes, or the case's own resolution.
    #[arg(long, value_delimiter = ',')]
    pub particles: Vec<f64>,
    /// Steps per run; default: to the end time for a case at its own resolution, else
    /// about 2e7 particle-steps.
    #[arg(long)]
    pub steps: Option<u64>,
    /// Thread counts to compare.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Smaller suite sizes (seconds, not minutes).
    #[arg(long)]
    pub quick: bool,
    /// Runs per size and thread count; the median by rate is reported.
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Where the scaled case files go.
    #[arg(long, default_value = "bench")]
    pub dir: PathBuf,
}

/// One measured run.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchRow {
    pub case: String,
    pub dimension: usize,
    pub fluid_particles: u64,
    pub boundary_particles: u64,
    pub threads: usize,
    pub steps: u64,
    pub wall_seconds: f64,
    /// Time in steps (wall minus set-up), the base of the rates.
    pub step_seconds: f64,
    pub fluid_particle_steps_per_second: f64,
    pub particle_steps_per_second: f64,
    pub pair_interactions_per_second: f64,
    pub ns_per_pair: f64,
    pub ns_per_particle_step: f64,
    pub mean_neighbours: f64,
    pub peak_rss_bytes: Option<u64>,
    pub bytes_per_particle: Option<f64>,
    /// Seconds per phase over the steps, recording included.
    pub phase_seconds: Vec<(String, f64)>,
    /// The machine that made the figures.
    pub cpu: super::cpu::Cpu,
}

fn preset(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The case text and display name of `spec` (a preset name or a file).
fn case_text(spec: &str) -> Result<(String, String), Failure> {
    if let Some(t) = preset(spec) {
        return Ok((spec.to_string(), t.to_string()));
    }
    let path = Path::new(spec);
    let text = std::fs::read_to_string(path).map_err(|e| {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        Failure::usage(format!(
            "{spec}: {e} (not a file, nor a preset: {})",
            names.join(", ")
        ))
    })?;
    let text = crate::with_geometry(path, text).map_err(|e| Failure::usage(e.to_string()))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| spec.to_string());
    Ok((name, text))
}

fn parse(text: &str, name: &str) -> Result<sph_proto::Case, Failure> {
    sph_proto::parse_case(text, &sph_proto::Limits::default()).map_err(|e| {
        let lines: Vec<String> = e.errors().iter().map(|f| f.to_string()).collect();
        Failure::usage(format!("{name}: {}", lines.join("; ")))
    })
}

/// Fluid and boundary (wall) particles the case builds, walls auto-layered included.
fn counts(case: &sph_proto::Case) -> Result<(usize, usize), Failure> {
    let scene = sph_runner::scene::scene_from_case(case);
    let err = |e: sph_engine::EngineError| Failure::usage(format!("{}: {e}", case.name));
    Ok(match case.dimension {
        1 => {
            let p = scene.particles::<1>().map_err(err)?;
            (p.x.len(), p.wall_x.len())
        }
        2 => {
            let p = scene.particles::<2>().map_err(err)?;
            (p.x.len(), p.wall_x.len())
        }
        _ => {
            let p = scene.particles::<3>().map_err(err)?;
            (p.x.len(), p.wall_x.len())
        }
    })
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Refines every block's spacing by about `factor`, keeping each box a whole number of
/// spacings along every axis: a box of `n_k` spacings has cells of `g` spacings
/// (`g = gcd(n_k)`), and the new spacing splits such a cell into `round(g · factor)`.
fn refine(case: &mut Value, factor: f64) {
    let Some(blocks) = case["particles"].as_array_mut() else {
        return;
    };
    for b in blocks {
        let Some(s) = b["spacing"].as_f64() else {
            continue;
        };
        let (lo, hi) = (&b["box"]["min"], &b["box"]["max"]);
        let counts: Option<Vec<u64>> = lo.as_array().zip(hi.as_array()).map(|(lo, hi)| {
            lo.iter()
                .zip(hi)
                .map(|(a, b)| {
                    ((b.as_f64().unwrap_or(0.0) - a.as_f64().unwrap_or(0.0)) / s).round() as u64
                })
                .collect()
        });
        let g = counts
            .filter(|c| !c.is_empty() && c.iter().all(|&n| n > 0))
            .map_or(0, |c| c.iter().fold(0, |g, &n| gcd(g, n)));
        b["spacing"] = if g > 0 {
            let m = ((g as f64) * factor).round().max(1.0);
            Value::from(s * g as f64 / m)
        } else {
            Value::from(s / factor)
        };
    }
}

/// The case JSON refined so that fluid plus boundary particles come near `target`, with its
/// counts. Walls grow as a surface, fluid as a volume, so the factor is corrected twice.
fn scaled(text: &str, name: &str, target: f64) -> Result<(Value, usize, usize), Failure> {
    let base: Value =
        serde_json::from_str(text).map_err(|e| Failure::usage(format!("{name}: {e}")))?;
    let case = parse(text, name)?;
    let d = case.dimension as f64;
    let (mut fluid, mut wall) = counts(&case)?;
    let mut factor = 1.0;
    let mut out = base.clone();
    for _ in 0..3 {
        let total = (fluid + wall) as f64;
        if (total / target - 1.0).abs() < 0.03 {
            break;
        }
        factor *= (target / total).powf(1.0 / d);
        out = base.clone();
        refine(&mut out, factor);
        let c = parse(&out.to_string(), name)?;
        (fluid, wall) = counts(&c)?;
    }
    Ok((out, fluid, wall))
}

fn median_by_rate(mut rows: Vec<BenchRow>) -> BenchRow {
    rows.sort_by(|a, b| {
        a.particle_steps_per_second
            .total_cmp(&b.particle_steps_per_second)
    });
    rows.swap_remove(rows.len() / 2)
}

fn row_from(name: &str, dimension: usize, threads: usize, s: &Value) -> Result<BenchRow, Failure> {
    let num = |k: &str| {
        s[k].as_f64()
            .ok_or_else(|| Failure::failed(format!("{name}: the run reported no {k}")))
    };
    let fluid = num("particles")?;
    let boundary = num("wall_particles")?;
    let steps = num("steps")?;
    let wall = num("wall_seconds")?;
    let step_seconds = (wall - num("setup_seconds")?).max(1e-9);
    let pairs = num("pairs")?;
    let mut phase_seconds: Vec<(String, f64)> = [
        "neighbour_search",
        "density",
        "walls",
        "forces",
        "integration",
        "diagnostics",
    ]
    .iter()
    .map(|k| (k.to_string(), s["phase_seconds"][k].as_f64().unwrap_or(0.0)))
    .collect();
    phase_seconds.push(("recording".into(), num("recording_seconds")?));
    let peak = s["peak_rss_bytes"].as_u64();
    Ok(BenchRow {
        case: name.to_string(),
        dimension,
        fluid_particles: fluid as u64,
        boundary_particles: boundary as u64,
        threads,
        steps: steps as u64,
        wall_seconds: wall,
        step_seconds,
        fluid_particle_steps_per_second: fluid * steps / step_seconds,
        particle_steps_per_second: (fluid + boundary) * steps / step_seconds,
        pair_interactions_per_second: pairs / step_seconds,
        ns_per_pair: if pairs > 0.0 {
            step_seconds * 1e9 / pairs
        } else {
            0.0
        },
        ns_per_particle_step: step_seconds * 1e9 / ((fluid + boundary) * steps).max(1.0),
        mean_neighbours: s["mean_neighbours"].as_f64().unwrap_or(0.0),
        peak_rss_bytes: peak,
        bytes_per_particle: peak.map(|b| b as f64 / (fluid + boundary).max(1.0)),
        phase_seconds,
        cpu: super::cpu::Cpu::detect(),
    })
}

/// Runs the benchmark and prints one row per case, size and thread count.
pub fn bench(opts: &BenchArgs, json: bool) -> Result<(), Failure> {
    if opts.threads.is_empty() || opts.threads.contains(&0) {
        return Err(Failure::usage("--threads: give thread counts ≥ 1"));
    }
    if opts.particles.iter().any(|&n| !(n >= 1.0 && n.is_finite())) {
        return Err(Failure::usage("--particles: give counts ≥ 1"));
    }
    if opts.steps == Some(0) {
        return Err(Failure::usage("--steps: must be ≥ 1"));
    }
    // (name, case text, target sizes; empty = as given)
    let plan: Vec<(String, String, Vec<f64>)> = match &opts.case {
        Some(spec) => {
            let (name, text) = case_text(spec)?;
            vec![(name, text, opts.particles.clone())]
        }
        None => {
            let suite = if opts.quick { QUICK } else { SUITE };
            suite
                .iter()
                .map(|(n, sizes)| {
                    let sizes = if opts.particles.is_empty() {
                        sizes.to_vec()
                    } else {
                        opts.particles.clone()
                    };
                    (
                        n.to_string(),
                        preset(n).unwrap_or_default().to_string(),
                        sizes,
                    )
                })
                .collect()
        }
    };
    std::fs::create_dir_all(&opts.dir)
        .map_err(|e| Failure::failed(format!("{}: {e}", opts.dir.display())))?;
    let cpu = super::cpu::Cpu::detect();
    if !json {
        println!("{}", cpu.line());
        print_header();
    }
    for (name, text, sizes) in &plan {
        let runs: Vec<(Value, usize, usize, bool)> = if sizes.is_empty() {
            let case = parse(text, name)?;
            let (f, w) = counts(&case)?;
            let v: Value =
                serde_json::from_str(text).map_err(|e| Failure::usage(format!("{name}: {e}")))?;
            vec![(v, f, w, true)]
        } else {
            sizes
                .iter()
                .map(|&n| scaled(text, name, n).map(|(v, f, w)| (v, f, w, false)))
                .collect::<Result<_, _>>()?
        };
        for (case, fluid, wall, own_size) in runs {
            let n = (fluid + wall) as f64;
            let steps = match (opts.steps, own_size) {
                (Some(s), _) => Some(s),
                (None, true) => None,
                (None, false) => {
                    let work = if opts.quick { 0.1 * WORK } else { WORK };
                    Some((work / n).clamp(10.0, 2000.0) as u64)
                }
            };
            let file = opts.dir.join(format!("{name}-{}.json", fluid + wall));
            std::fs::write(&file, case.to_string())
                .map_err(|e| Failure::failed(format!("{}: {e}", file.display())))?;
            let dimension = case["dimension"].as_u64().unwrap_or(0) as usize;
            for &threads in &opts.threads {
                let mut rows = Vec::new();
                for _ in 0..opts.repeat.max(1) {
                    let s = run_json(&file, threads, steps).map_err(|e| {
                        Failure::failed(format!("{name} at {} particles: {e}", fluid + wall))
                    })?;
                    rows.push(row_from(name, dimension, threads, &s)?);
                }
                let row = median_by_rate(rows);
                if json {
                    println!("{}", serde_json::to_string(&row).unwrap_or_default());
                } else {
                    print_row(&row);
                }
            }
        }
    }
    Ok(())
}

fn print_header() {
    println!(
        "{:<14} {:>9} {:>8} {:>3} {:>6} {:>8} {:>10} {:>10} {:>10} {:>7} {:>6} {:>6}  time split % (search density walls forces integration diagnostics recording)",
        "case",
        "fluid",
        "boundary",
        "thr",
        "steps",
        "wall s",
        "fluid p-s/s",
        "all p-s/s",
        "pairs/s",
        "ns/pair",
        "nbrs",
        "B/ptcl",
    );
}

fn print_row(r: &BenchRow) {
    let total: f64 = r
        .phase_seconds
        .iter()
        .map(|(_, s)| s)
        .sum::<f64>()
        .max(1e-12);
    let split: Vec<String> = r
        .phase_seconds
        .iter()
        .map(|(_, s)| format!("{:.1}", 100.0 * s / total))
        .collect();
    println!(
        "{:<14} {:>9} {:>8} {:>3} {:>6} {:>8.3} {:>10.3e} {:>10.3e} {:>10.3e} {:>7.2} {:>6.1} {:>6}  {}",
        r.case,
        r.fluid_particles,
        r.boundary_particles,
        r.threads,
        r.steps,
        r.wall_seconds,
        r.fluid_particle_steps_per_second,
        r.particle_steps_per_second,
        r.pair_interactions_per_second,
        r.ns_per_pair,
        r.mean_neighbours,
        r.bytes_per_particle
            .map(|b| format!("{b:.0}"))
            .unwrap_or_else(|| "-".into()),
        split.join(" "),
    );
}
