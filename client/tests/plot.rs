//! `sph plot`'s drawing: a short Sod run drawn to SVG and PNG, and, through the `sph` binary, a
//! short run of each liquid preset drawn against its reference. Each liquid test checks the
//! comparison's panels and series by their labels (present with the reference, absent
//! without it), and the figures it shows against the engine's reference modules.

use std::path::Path;

use sph_client::plot::{self, PlotInput};
use sph_engine::Frame;
use sph_proto::DiagnosticsRecord;
use sph_runner::reference::{CaseReference, ChannelSlabs};
use sph_runner::{Observer, ObserverError};

/// Preset `name` as JSON, for the tests that edit it (the e2e harness reads the file).
fn preset_json(name: &str) -> serde_json::Value {
    serde_json::from_str(&sph_e2e::preset(name)).unwrap()
}

/// Collects every step's diagnostics.
#[derive(Debug, Default)]
struct Diagnostics(Vec<DiagnosticsRecord>);

impl Observer for Diagnostics {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.0.push(*d);
        Ok(())
    }
}

/// The Sod 1D preset run to t = 0.05.
fn short_sod() -> (
    String,
    Vec<DiagnosticsRecord>,
    Vec<Frame<'static>>,
    CaseReference,
) {
    let path = format!("{}/../cases/sod_1d.json", env!("CARGO_MANIFEST_DIR"));
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    case["time"]["end"] = 0.05.into();
    let case = sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap();
    let tube = sph_runner::reference::case_reference(&case).expect("sod_1d declares a shock tube");
    assert!(matches!(tube, CaseReference::ShockTube(_)));
    let mut diagnostics = Diagnostics::default();
    let summary = sph_runner::run(&case, &mut diagnostics).unwrap();
    (
        case.name.clone(),
        diagnostics.0,
        vec![summary.final_frame],
        tube,
    )
}

/// `SPH_PLOT_KEEP=DIR` keeps the figures in DIR for a look; else `temp`.
fn kept_or(temp: &Path) -> std::path::PathBuf {
    std::env::var_os("SPH_PLOT_KEEP").map_or(temp.to_path_buf(), Into::into)
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{} is not a PNG",
        path.display()
    );
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let info = reader.info();
    (info.width, info.height)
}

#[test]
fn a_sod_run_draws_to_svg_and_png_with_the_profiles() {
    let (name, diagnostics, frames, tube) = short_sod();
    assert!(diagnostics.len() > 10, "{} steps", diagnostics.len());
    let input = PlotInput {
        title: &name,
        diagnostics: &diagnostics,
        frames: &frames,
        reference: Some(&tube),
        probes: &[],
    };
    let dir = tempfile::tempdir().unwrap();
    let out = kept_or(dir.path());

    let svg_path = out.join("sod.svg");
    plot::plot(&input, &svg_path).unwrap();
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let trimmed = svg.trim();
    assert!(trimmed.starts_with("<svg") || trimmed.starts_with("<?xml"));
    assert!(trimmed.ends_with("</svg>"));
    assert_eq!(
        svg.matches("<text").count(),
        svg.matches("</text>").count(),
        "every text element is closed"
    );
    assert_eq!(svg.matches('<').count(), svg.matches('>').count());
    for label in [
        "sod_1d",
        "t = 0.05",
        "kinetic",
        "internal",
        "total",
        "(E − E₀)/|E₀|",
        "p_x",
        "Density ρ",
        "Velocity v",
        "Pressure P",
        "Specific internal energy u",
        "particles",
        "exact (Riemann)",
    ] {
        assert!(svg.contains(label), "the SVG lacks {label:?}");
    }
    // No gravity, and a 1D tube has no angular momentum about the origin.
    assert!(!svg.contains("potential"));
    assert!(!svg.contains("|L|"));

    let png_path = out.join("sod.png");
    plot::plot(&input, &png_path).unwrap();
    let size = plot::canvas_size(&input);
    assert_eq!(png_size(&png_path), size);
    assert!(size.1 > size.0 / 2, "the profile panels make it tall");
}

#[test]
fn without_a_reference_only_the_diagnostics_are_drawn() {
    let (name, diagnostics, frames, _) = short_sod();
    let input = PlotInput {
        title: &name,
        diagnostics: &diagnostics,
        frames: &frames,
        reference: None,
        probes: &[],
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no_reference.PNG");
    plot::plot(&input, &path).unwrap();
    let size = png_size(&path);
    assert_eq!(size, plot::canvas_size(&input));
    let with = PlotInput {
        reference: None,
        probes: &[],
        ..input
    };
    assert_eq!(plot::canvas_size(&with), size);

    let svg_path = dir.path().join("no_reference.svg");
    plot::plot(&input, &svg_path).unwrap();
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert!(svg.contains("kinetic") && !svg.contains("Density"));
}

#[test]
fn an_unknown_extension_is_an_error_that_names_it() {
    let (name, diagnostics, frames, tube) = short_sod();
    let input = PlotInput {
        title: &name,
        diagnostics: &diagnostics,
        frames: &frames,
        reference: Some(&tube),
        probes: &[],
    };
    let dir = tempfile::tempdir().unwrap();
    for file in ["plot.jpg", "plot.pdf", "plot.svg.gz"] {
        let path = dir.path().join(file);
        let err = plot::plot(&input, &path).unwrap_err().to_string();
        let ext = file.rsplit('.').next().unwrap();
        assert!(err.contains(&format!(".{ext}")), "{file}: {err}");
        assert!(err.contains(".svg") && err.contains(".png"), "{err}");
        assert!(!path.exists());
    }
    let err = plot::plot(&input, &dir.path().join("plot"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("no file extension"), "{err}");
}

#[test]
fn no_diagnostics_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let input = PlotInput {
        title: "empty",
        diagnostics: &[],
        frames: &[],
        reference: None,
        probes: &[],
    };
    assert!(plot::plot(&input, &dir.path().join("empty.svg")).is_err());
}

#[test]
fn decimation_bounds_the_points_and_keeps_the_ends_and_the_extremes() {
    let n = 1_000_000;
    let mut points: Vec<(f64, f64)> = (0..n)
        .map(|i| (i as f64, (i as f64 * 1e-3).sin()))
        .collect();
    points[123_457].1 = 5.0;
    points[876_543].1 = -7.0;
    let d = plot::decimate(&points, plot::MAX_LINE_POINTS);
    assert!(d.len() <= plot::MAX_LINE_POINTS, "{}", d.len());
    assert!(d.len() >= plot::MAX_LINE_POINTS - 4, "{}", d.len());
    assert_eq!(d[0], points[0]);
    assert_eq!(*d.last().unwrap(), points[n - 1]);
    assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
    assert!(d.contains(&points[123_457]) && d.contains(&points[876_543]));
    // Short series are kept whole.
    assert_eq!(plot::decimate(&points[..100], 2000), points[..100].to_vec());
}

#[test]
fn a_long_run_plots_quickly() {
    // 300k steps of synthetic diagnostics with a slow drift and an angular momentum.
    let n = 300_000;
    let diagnostics: Vec<DiagnosticsRecord> = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-5;
            DiagnosticsRecord {
                step: i as u64,
                t,
                dt: 1e-5,
                kinetic_energy: 0.5 + 0.1 * (t * 20.0).sin(),
                internal_energy: 2.0 - 0.1 * (t * 20.0).sin(),
                potential_energy: -0.25,
                total_energy: 2.25 + 1e-7 * t,
                momentum: [1e-3 * t, -2e-3 * t, 0.0].into(),
                angular_momentum: [0.0, 0.0, 0.3 + t].into(),
                mass: 1.0,
                mean_neighbours: 30.0,
                max_neighbours: 40,
            }
        })
        .collect();
    let input = PlotInput {
        title: "synthetic",
        diagnostics: &diagnostics,
        frames: &[],
        reference: None,
        probes: &[],
    };
    let dir = tempfile::tempdir().unwrap();
    let out = kept_or(dir.path());
    let started = std::time::Instant::now();
    let svg_path = out.join("long.svg");
    plot::plot(&input, &svg_path).unwrap();
    plot::plot(&input, &out.join("long.png")).unwrap();
    println!("two plots of {n} steps in {:?}", started.elapsed());
    let svg = std::fs::read_to_string(svg_path).unwrap();
    for label in ["potential", "p_y", "|L| (right axis)"] {
        assert!(svg.contains(label), "the SVG lacks {label:?}");
    }
    // Decimated: a few lines of at most 2000 points each, not 300k.
    assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
}

// ---------------------------------------------------------------------------------------------
// The liquid presets, through the `sph` binary.

fn sph(args: &[&str]) -> std::process::Output {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("sph runs");
    assert!(
        o.status.success(),
        "sph {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Writes `case` into `dir` as `NAME.json`.
fn write_case(dir: &Path, name: &str, case: &serde_json::Value) -> std::path::PathBuf {
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, case.to_string()).unwrap();
    path
}

/// `sph plot SOURCE -o DIR/NAME.svg`: the SVG's text, checked to be a whole, non-empty SVG.
fn plot_svg(source: &Path, dir: &Path, name: &str) -> String {
    let out = dir.join(format!("{name}.svg"));
    let o = sph(&[
        "plot",
        source.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("{name}.svg")));
    let svg = std::fs::read_to_string(&out).unwrap();
    let trimmed = svg.trim();
    assert!(trimmed.starts_with("<svg") || trimmed.starts_with("<?xml"));
    assert!(trimmed.ends_with("</svg>"));
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    assert!(svg.len() > 10_000, "{} bytes", svg.len());
    svg
}

/// Plots `case` (run on the fly) with its reference and without it: the labels of the
/// comparison are in the first figure and in none of them in the second. Returns the first.
fn plot_with_and_without_reference(
    name: &str,
    case: &serde_json::Value,
    labels: &[&str],
) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = kept_or(dir.path());
    let svg = plot_svg(&write_case(dir.path(), name, case), &out, name);
    for label in labels.iter().chain(&[name, "kinetic", "total"]) {
        assert!(svg.contains(label), "{name}: the SVG lacks {label:?}");
    }
    let mut bare = case.clone();
    bare.as_object_mut().unwrap().remove("reference");
    let bare_name = format!("{name}_no_reference");
    let plain = plot_svg(
        &write_case(dir.path(), &bare_name, &bare),
        dir.path(),
        &bare_name,
    );
    assert!(plain.contains("kinetic"));
    for label in labels {
        assert!(
            !plain.contains(label),
            "{name}: {label:?} without a reference"
        );
    }
    svg
}

#[test]
fn the_hydrostatic_tank_plots_its_pressure_against_depth() {
    // 20 × 20 particles to t = 0.2: a few hundred steps.
    let mut case = preset_json("hydrostatic_tank_2d");
    case["particles"][0]["spacing"] = 0.05.into();
    case["time"]["end"] = 0.2.into();
    case["output"]["frame_interval"] = 0.05.into();
    plot_with_and_without_reference(
        "hydrostatic_tank_2d",
        &case,
        &[
            "Pressure against depth at t = 0.2",
            "ρ0 g (H − z)",
            "slab means (10 slabs)",
            "Slab-mean pressure error",
            "pressure profile, % of ρ0 g H",
            "max speed, % of √(gH)",
        ],
    );
}

/// A channel flow run to t = 0.1 (a tenth of the diffusion time L²/ν) and recorded; its plot,
/// drawn from the recording, shows the profiles at the recorded times with each one's largest
/// slab error as the reference module measures it on the recorded frame.
fn channel_flow_plot(name: &str, flow: &str) {
    let mut case = preset_json(name);
    case["time"]["end"] = 0.1.into();
    case["output"]["frame_interval"] = 0.025.into();
    let dir = tempfile::tempdir().unwrap();
    let recording = dir.path().join(format!("{name}.mcap"));
    sph(&[
        "run",
        write_case(dir.path(), name, &case).to_str().unwrap(),
        "-o",
        recording.to_str().unwrap(),
    ]);
    let svg = plot_svg(&recording, &kept_or(dir.path()), name);
    let rec = sph_runner::recording::read(&recording).unwrap();
    let parsed = sph_proto::parse_case(&case.to_string(), &Default::default()).unwrap();
    let Some(CaseReference::ChannelFlow(ChannelSlabs { channel, slabs, .. })) =
        sph_runner::reference::case_reference(&parsed)
    else {
        panic!("{name} declares a channel flow");
    };
    let last = rec.frames.last().unwrap();
    assert!((last.t - 0.1).abs() < 1e-9, "{}", last.t);
    let max = 100.0 * channel.errors(last, slabs).max;
    for label in [
        format!("{flow}: velocity across the channel"),
        "SPH (slab means)".into(),
        "series, t = 0.1".into(),
        "series, t = 0.05".into(),
        "series, t = 0.025".into(),
        format!("{flow}: SPH − series in each slab"),
        format!("t = 0.1 (max {max:.2} %)"),
    ] {
        assert!(svg.contains(&label), "{name}: the SVG lacks {label:?}");
    }
    // The three halvings of 0.1 that were recorded (0.1, 0.05, 0.025), and no other time.
    assert_eq!(svg.matches("series, t = ").count(), 3);
}

#[test]
fn poiseuille_plots_its_profiles_against_the_series() {
    channel_flow_plot("poiseuille_2d", "Poiseuille");
}

#[test]
fn couette_plots_its_profiles_against_the_series() {
    channel_flow_plot("couette_2d", "Couette");
}

#[test]
fn the_dam_break_plots_its_front_against_martin_and_moyce() {
    // 10 × 20 particles to t = 0.25, T = 1.1: past the first measurement (T = 0.832).
    let mut case = preset_json("dam_break_2d");
    case["particles"][0]["spacing"] = 0.1.into();
    case["time"]["end"] = 0.25.into();
    case["output"]["frame_interval"] = 0.05.into();
    let svg = plot_with_and_without_reference(
        "dam_break_2d",
        &case,
        &[
            "Surge front",
            "Z / a",
            "Martin &amp; Moyce 1952",
            "Front ahead of Martin &amp; Moyce",
        ],
    );
    // The measurements up to the run's T = 1.1 are drawn as 10 × 10 squares: only the first
    // (T = 0.832), and the legend's swatch is the other square.
    let squares = svg.matches(r#"width="10" height="10""#).count();
    assert_eq!(squares, 2, "{squares} squares");
}

#[test]
fn the_cavity_plots_its_centre_line_against_ghia() {
    // The preset's 50 × 50 to t = 0.1 (about 200 steps): far from steady, but the comparison
    // is drawn all the same.
    let mut case = preset_json("lid_driven_cavity_2d");
    case["time"]["end"] = 0.1.into();
    case["output"]["frame_interval"] = 0.05.into();
    let svg = plot_with_and_without_reference(
        "lid_driven_cavity_2d",
        &case,
        &[
            "u on the vertical centre line at t = 0.1",
            "SPH (rows of one spacing)",
            "Ghia et al. 1982, Re = 100",
            "SPH − Ghia at the tabulated points (max ",
        ],
    );
    // Ghia's 17 points and the legend's swatch, as 10 × 10 squares.
    let squares = svg.matches(r#"width="10" height="10""#).count();
    assert_eq!(squares, 18, "{squares} squares");
    // Another Reynolds number has no table: the profile is drawn, without Ghia.
    let mut re400 = case.clone();
    re400["reference"]["lid_driven_cavity"]["reynolds"] = 400.0.into();
    let dir = tempfile::tempdir().unwrap();
    let svg = plot_svg(
        &write_case(dir.path(), "re400", &re400),
        dir.path(),
        "re400",
    );
    assert!(svg.contains("SPH (rows of one spacing)"));
    assert!(svg.contains("No Ghia et al. table at Re = 400"));
    assert!(!svg.contains("Ghia et al. 1982"));
}

#[test]
fn the_taylor_green_vortex_plots_its_decay_against_the_exact_one() {
    // 20 × 20 particles to t = 0.1, frames every 0.02: about a hundred steps.
    let mut case = preset_json("taylor_green_2d");
    case["particles"][0]["spacing"] = 0.05.into();
    case["time"]["end"] = 0.1.into();
    case["output"]["frame_interval"] = 0.02.into();
    let dir = tempfile::tempdir().unwrap();
    let recording = dir.path().join("taylor_green_2d.mcap");
    sph(&[
        "run",
        write_case(dir.path(), "taylor_green_2d", &case)
            .to_str()
            .unwrap(),
        "-o",
        recording.to_str().unwrap(),
    ]);
    let svg = plot_svg(&recording, &kept_or(dir.path()), "taylor_green_2d");
    for label in [
        "Maximum speed, Re = 100",
        "exact U e^(−8π² U t / (Re L))",
        "Maximum speed against the exact decay",
        "(SPH − exact) / exact (%)",
    ] {
        assert!(svg.contains(label), "the SVG lacks {label:?}");
    }
    // Every recorded frame is a point of the SPH line in both panels (a dot of radius 3 each,
    // and one in each legend swatch).
    let rec = sph_runner::recording::read(&recording).unwrap();
    assert_eq!(rec.frames.len(), 6, "t = 0, 0.02, …, 0.1");
    assert_eq!(svg.matches(r#"r="3""#).count(), 2 * (6 + 1));
    // The same run without its reference draws no decay.
    let mut bare = case.clone();
    bare.as_object_mut().unwrap().remove("reference");
    let plain = plot_svg(&write_case(dir.path(), "bare", &bare), dir.path(), "bare");
    assert!(plain.contains("kinetic") && !plain.contains("Maximum speed"));
}

#[test]
fn sph_plot_of_a_missing_recording_or_an_invalid_case_fails_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.svg");
    let run = |source: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_sph"))
            .args([
                "plot",
                source.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap()
    };
    let missing = run(&dir.path().join("missing.mcap"));
    assert_eq!(missing.status.code(), Some(1));
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        err.contains("missing.mcap") && err.trim_end().lines().count() == 1,
        "{err}"
    );
    let mut bad = preset_json("dam_break_2d");
    bad["particles"][0]["spacing"] = (-0.1).into();
    let invalid = run(&write_case(dir.path(), "bad", &bad));
    assert_eq!(invalid.status.code(), Some(2));
    let err = String::from_utf8_lossy(&invalid.stderr);
    assert!(err.contains("/particles/0/spacing"), "{err}");
    assert!(!out.exists());
}
