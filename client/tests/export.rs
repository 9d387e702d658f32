//! `sph export` as a user drives it: the files and the `.pvd` times of a recorded run with
//! walls, the exit codes of bad input, a frame read back by VTK's own readers (PyPI's `vtk`,
//! what ParaView uses) with exactly the recorded values, and sphd's zip of the same job holding
//! the same files byte for byte.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use sph_engine::Frame;
use sph_runner::recording::Recording;

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("sph runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A short, coarse hydrostatic tank: fluid and wall particles, four frames.
fn small_tank() -> String {
    let mut case: serde_json::Value =
        serde_json::from_str(&sph_e2e::preset("hydrostatic_tank_2d")).unwrap();
    case["particles"][0]["spacing"] = 0.1.into();
    case["time"]["end"] = 0.05.into();
    case["output"]["frame_interval"] = 0.02.into();
    case.to_string()
}

/// [`small_tank`] recorded into `dir` by `sph run`.
fn recorded(dir: &Path) -> (PathBuf, Recording) {
    let case_path = dir.join("case.json");
    std::fs::write(&case_path, small_tank()).unwrap();
    let path = dir.join("rec.mcap");
    let o = sph(&[
        "run",
        case_path.to_str().unwrap(),
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = sph_runner::recording::read(&path).unwrap();
    assert!(rec.frames.len() >= 3 && !rec.boundary.is_empty());
    (path, rec)
}

/// The walls of frame `f`: the latest boundary frame at or before its time.
fn walls_of<'r>(rec: &'r Recording, f: &Frame) -> &'r Frame<'static> {
    rec.boundary
        .iter()
        .rev()
        .find(|b| b.t <= f.t)
        .expect("walls")
}

fn export(rec: &Path, format: &str, out: &Path) -> Output {
    let (rec, out) = (rec.to_str().unwrap(), out.to_str().unwrap());
    sph(&["export", rec, "--format", format, "-o", out, "--json"])
}

#[test]
fn export_writes_every_frame_with_its_walls_and_the_recordings_times() {
    let dir = tempfile::tempdir().unwrap();
    let (path, rec) = recorded(dir.path());
    for format in ["vtp", "vtu"] {
        let out = dir.path().join(format!("out-{format}"));
        let o = export(&path, format, &out);
        assert!(o.status.success(), "{}", stderr(&o));
        let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(summary["frames"], rec.frames.len());
        assert_eq!(summary["format"], format);

        let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
        let doc = roxmltree::Document::parse(&pvd).unwrap();
        let sets: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("DataSet"))
            .map(|n| {
                let t: f64 = n.attribute("timestep").unwrap().parse().unwrap();
                (n.attribute("file").unwrap().to_string(), t)
            })
            .collect();
        let times: Vec<f64> = sets.iter().map(|s| s.1).collect();
        assert_eq!(times, rec.frames.iter().map(|f| f.t).collect::<Vec<_>>());
        let mut files: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        files.sort();
        let mut expected: Vec<_> = sets.iter().map(|s| s.0.clone()).collect();
        expected.push("frames.pvd".into());
        assert_eq!(files, expected);

        for ((file, _), frame) in sets.iter().zip(&rec.frames) {
            let bytes = std::fs::read(out.join(file)).unwrap();
            let head = String::from_utf8_lossy(&bytes[..1024.min(bytes.len())]).into_owned();
            let n = frame.x.len() + walls_of(&rec, frame).x.len();
            assert!(
                head.contains(&format!("NumberOfPoints=\"{n}\"")),
                "{file}: {head}"
            );
            assert!(file.ends_with(format));
        }
    }
}

#[test]
fn bad_input_is_one_line_and_exit_code_1_or_2() {
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = recorded(dir.path());
    let not_a_recording = dir.path().join("case.json");
    let out = dir.path().join("out");
    let cases: [(&Path, &str, &Path, i32, &str); 4] = [
        (
            Path::new("/nonexistent/rec.mcap"),
            "vtp",
            &out,
            2,
            "no such recording",
        ),
        (&not_a_recording, "vtp", &out, 1, "not a readable recording"),
        (&path, "vtk", &out, 2, "--format"),
        (&path, "vtp", &not_a_recording, 2, "not a directory"),
    ];
    for (rec, format, out, code, says) in cases {
        let o = export(rec, format, out);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("error: ") && err.contains(says), "{err}");
    }
}

/// Runs `client/tests/read_vtk.py` on `file`: `None` (with a note) when the `vtk` module is
/// missing, unless `SPH_REQUIRE_PYTHON` is set (CI installs it), where that fails.
fn vtk_reads(file: &Path) -> Option<serde_json::Value> {
    let script = format!("{}/tests/read_vtk.py", env!("CARGO_MANIFEST_DIR"));
    let required = std::env::var_os("SPH_REQUIRE_PYTHON").is_some();
    let python = std::env::var("SPH_PYTHON").unwrap_or_else(|_| "python3".into());
    let o = match Command::new(&python).arg(&script).arg(file).output() {
        Ok(o) => o,
        Err(e) if !required => {
            eprintln!("note: {python} not available ({e}); VTK read-back skipped");
            return None;
        }
        Err(e) => panic!("{python}: {e}"),
    };
    if o.status.code() == Some(3) && !required {
        eprintln!("note: python's vtk module is missing; VTK read-back skipped");
        return None;
    }
    assert!(o.status.success(), "read_vtk.py: {}", stderr(&o));
    Some(serde_json::from_slice(&o.stdout).unwrap())
}

/// Where a frame keeps a scalar field.
type Field = for<'f> fn(&'f Frame<'_>) -> &'f [f64];

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn vtks_own_readers_read_a_frame_back_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let (path, rec) = recorded(dir.path());
    let k = rec.frames.len() - 1;
    let (fluid, walls) = (&rec.frames[k], walls_of(&rec, &rec.frames[k]));
    let both = [fluid, walls];
    let n = fluid.x.len() + walls.x.len();
    for format in ["vtp", "vtu"] {
        let out = dir.path().join(format!("out-{format}"));
        assert!(export(&path, format, &out).status.success());
        let Some(read) = vtk_reads(&out.join(format!("frame_{k:06}.{format}"))) else {
            return;
        };
        assert_eq!(read["points"], n);
        assert_eq!(read["cells"], n, "one vertex cell per particle");
        assert_eq!(read["cell_sizes"], serde_json::json!([1]));
        let xyz: Vec<f64> = both
            .iter()
            .flat_map(|f| f.x.iter().flatten().copied())
            .collect();
        assert_eq!(f64s(&read["xyz"]), xyz);
        let arrays = &read["arrays"];
        let velocity: Vec<f64> = both
            .iter()
            .flat_map(|f| f.v.iter().flatten().copied())
            .collect();
        assert_eq!(arrays["velocity"]["components"], 3);
        assert_eq!(f64s(&arrays["velocity"]["values"]), velocity);
        let scalars: [(&str, Field); 5] = [
            ("rho", |f| &f.rho),
            ("p", |f| &f.p),
            ("u", |f| &f.u),
            ("h", |f| &f.h),
            ("m", |f| &f.m),
        ];
        for (name, field) in scalars {
            assert_eq!(arrays[name]["type"], "double", "{name}");
            let values: Vec<f64> = both.iter().flat_map(|f| field(f).iter().copied()).collect();
            assert_eq!(f64s(&arrays[name]["values"]), values, "{name}");
        }
        let ids: Vec<f64> = both
            .iter()
            .flat_map(|f| (0..f.x.len()).map(|i| i as f64))
            .collect();
        assert_eq!(f64s(&arrays["id"]["values"]), ids);
        let kinds: Vec<f64> = [(fluid, 0.0), (walls, 1.0)]
            .iter()
            .flat_map(|&(f, kind)| std::iter::repeat_n(kind, f.x.len()))
            .collect();
        assert_eq!(f64s(&arrays["kind"]["values"]), kinds);
    }
}

#[test]
fn sphds_zip_holds_the_files_of_sph_export_byte_for_byte() {
    let server = sph_e2e::Server::start();
    let job = server.submit(&small_tank());
    let job = server.wait(&job.id);
    assert_eq!(job.status.as_str(), "succeeded");
    let recording = server.download(&job.id);
    let dir = tempfile::tempdir().unwrap();
    for format in ["vtp", "vtu"] {
        let url = format!("{}/v1/jobs/{}/export?format={format}", server.url, job.id);
        let r = reqwest::blocking::get(url).unwrap();
        assert_eq!(r.status().as_u16(), 200);
        assert_eq!(r.headers()["content-type"], "application/zip");
        let bytes = r.bytes().unwrap();
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes.to_vec())).unwrap();

        let out = dir.path().join(format);
        assert!(export(&recording, format, &out).status.success());
        let mut files: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        files.sort();
        let mut entries: Vec<String> = zip.file_names().map(String::from).collect();
        entries.sort();
        assert_eq!(entries, files);
        assert!(files.len() >= 4, "{files:?}");
        for name in &files {
            let mut entry = Vec::new();
            std::io::Read::read_to_end(&mut zip.by_name(name).unwrap(), &mut entry).unwrap();
            let file = std::fs::read(out.join(name)).unwrap();
            assert!(entry == file, "{format}: {name} differs from sph export's");
        }
    }
}
