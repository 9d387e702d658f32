//! The MCAP recording of a job (docs/design.md §2), checked with the `mcap` crate's own reader and
//! with `sph_runner::recording`; and recovery of `.partial` files cut at arbitrary points.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Duration;

use foxglove::messages::PointCloud;
use foxglove::{Decode, Encode};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};
use sph_proto::{DiagnosticsRecord, JobStatus, StatusRecord};
use sph_runner::recorder::{partial_path, Recorder, FLUSH_INTERVAL};
use sph_runner::recording::{self, Message, Tail};
use sph_runner::{run_job, JobSpec, Observer, ObserverError};

/// 100 particles in a periodic unit box, two densities at one temperature, moving.
const CASE: &str = r#"{
  "name": "periodic_1d",
  "dimension": 1,
  "domain": { "min": [0.0], "max": [1.0], "boundaries": ["periodic"] },
  "particles": [
    { "box": { "min": [0.0], "max": [0.5] }, "spacing": 0.01,
      "density": 1.0, "pressure": 1.0, "velocity": [0.1] },
    { "box": { "min": [0.5], "max": [1.0] }, "spacing": 0.01,
      "density": 0.5, "pressure": 0.5, "velocity": [0.1] }
  ],
  "physics": { "eos": { "ideal_gas": { "gamma": 1.4 } } },
  "time": { "end": 0.01 },
  "output": { "frame_interval": 0.0025 }
}"#;
const N: usize = 100;

/// Everything the run handed to the observer, to compare the recording with.
#[derive(Default)]
struct Collect {
    diagnostics: Vec<DiagnosticsRecord>,
    frames: Vec<Frame<'static>>,
    statuses: Vec<StatusRecord>,
}

impl Observer for Collect {
    fn on_diagnostics(&mut self, d: &DiagnosticsRecord) -> Result<(), ObserverError> {
        self.diagnostics.push(*d);
        Ok(())
    }
    fn on_frame(&mut self, f: &Frame) -> Result<(), ObserverError> {
        self.frames.push(f.to_owned_frame());
        Ok(())
    }
    fn on_status(&mut self, s: &StatusRecord) -> Result<(), ObserverError> {
        self.statuses.push(s.clone());
        Ok(())
    }
}

/// Runs [`CASE`] with a recording at `path`.
fn record(path: &Path) -> Collect {
    let case = sph_proto::parse_case(CASE, &Default::default()).expect("valid case");
    let mut seen = Collect::default();
    let outcome = run_job(
        JobSpec {
            stop_after_steps: None,
            start: sph_runner::Start::Fresh,
            checkpoints: None,
            case: &case,
            case_json: CASE,
            recording: Some(path),
        },
        &mut seen,
    );
    assert_eq!(outcome.status.status, JobStatus::Succeeded, "{outcome:?}");
    assert_eq!(outcome.recording.as_deref(), Some(path));
    seen
}

/// One message as the `mcap` crate reads it.
struct Raw {
    topic: String,
    sequence: u32,
    log_time: u64,
    publish_time: u64,
    data: Vec<u8>,
}

fn raw_messages(bytes: &[u8]) -> Vec<Raw> {
    mcap::MessageStream::new(bytes)
        .expect("an MCAP file")
        .map(|m| {
            let m = m.expect("a readable message");
            Raw {
                topic: m.channel.topic.clone(),
                sequence: m.sequence,
                log_time: m.log_time,
                publish_time: m.publish_time,
                data: m.data.into_owned(),
            }
        })
        .collect()
}

fn on<'a>(messages: &'a [Raw], topic: &'a str) -> impl Iterator<Item = &'a Raw> {
    messages.iter().filter(move |m| m.topic == topic)
}

#[test]
fn a_run_is_recorded_as_specified() {
    let dir = tempfile::tempdir().unwrap();
    // The parent directory does not exist yet: the recorder creates it.
    let path = dir.path().join("jobs/1/run.mcap");
    let seen = record(&path);
    assert!(path.is_file());
    assert!(!partial_path(&path).exists(), "the .partial is renamed");
    // For the Python interop check (tests/read_mcap.py): keep a copy where asked.
    if let Some(out) = std::env::var_os("SPH_KEEP_RECORDING") {
        std::fs::copy(&path, out).unwrap();
    }
    let bytes = std::fs::read(&path).unwrap();

    // Channels, encodings, schemas.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let mut channels: Vec<_> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().expect("every channel has a schema");
            (
                c.topic.clone(),
                c.message_encoding.clone(),
                s.name.clone(),
                s.encoding.clone(),
            )
        })
        .collect();
    channels.sort();
    let expect = |t: &str, e: &str, s: &str, se: &str| {
        (t.to_string(), e.to_string(), s.to_string(), se.to_string())
    };
    assert_eq!(
        channels,
        vec![
            expect("/boundary", "protobuf", "foxglove.PointCloud", "protobuf"),
            expect("/diagnostics", "json", "sph.Diagnostics", "jsonschema"),
            expect("/particles", "protobuf", "foxglove.PointCloud", "protobuf"),
            expect("/probes", "json", "sph.Probes", "jsonschema"),
            expect("/status", "json", "sph.Status", "jsonschema"),
        ]
    );
    let foxglove_schema = PointCloud::get_schema().unwrap();
    for c in summary.channels.values() {
        let s = c.schema.as_ref().unwrap();
        match s.encoding.as_str() {
            "protobuf" => assert_eq!(&s.data[..], &foxglove_schema.data[..], "{}", c.topic),
            _ => {
                let schema: serde_json::Value = serde_json::from_slice(&s.data).unwrap();
                assert_eq!(schema["type"], "object", "{}", c.topic);
                assert!(schema["properties"]["step"].is_object(), "{}", c.topic);
            }
        }
    }
    assert!(!summary.chunk_indexes.is_empty());
    for chunk in &summary.chunk_indexes {
        assert_eq!(chunk.compression, "zstd");
    }

    // The case, as an attachment and as a metadata record.
    assert_eq!(summary.attachment_indexes.len(), 1);
    let index = &summary.attachment_indexes[0];
    assert_eq!(index.name, layout::CASE_ATTACHMENT);
    assert_eq!(index.media_type, "application/json");
    let attachment = mcap::read::attachment(&bytes, index).unwrap();
    assert_eq!(&attachment.data[..], CASE.as_bytes());
    assert_eq!(summary.metadata_indexes.len(), 1);
    let metadata = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(metadata.name, layout::CASE_METADATA);
    assert_eq!(
        metadata.metadata,
        BTreeMap::from([("json".to_string(), CASE.to_string())])
    );

    // Messages, in file order.
    let messages = raw_messages(&bytes);
    for pair in messages.windows(2) {
        assert!(pair[0].log_time <= pair[1].log_time, "log_time decreases");
    }
    for m in &messages {
        assert_eq!(m.publish_time, m.log_time);
        assert!(m.log_time >= layout::LOG_TIME_OFFSET_NS);
    }

    // Exactly one diagnostics message per step, steps 0..=N, at log_time(t).
    let diagnostics: Vec<(u32, u64, DiagnosticsRecord)> = on(&messages, "/diagnostics")
        .map(|m| {
            (
                m.sequence,
                m.log_time,
                serde_json::from_slice(&m.data).unwrap(),
            )
        })
        .collect();
    assert!(diagnostics.len() >= 3, "{} steps", diagnostics.len());
    for (i, (sequence, time, d)) in diagnostics.iter().enumerate() {
        assert_eq!(d.step, i as u64);
        assert_eq!(*sequence as u64, d.step);
        assert_eq!(*time, log_time(d.t));
    }
    let last = diagnostics.last().unwrap().2;
    assert!(
        (last.t - 0.01).abs() < 1e-12,
        "ends at t_end, not {}",
        last.t
    );
    let recorded: Vec<DiagnosticsRecord> = diagnostics.iter().map(|d| d.2).collect();
    assert_eq!(recorded, seen.diagnostics);

    // Frames: at t = 0 (log_time 1 s) first, at t_end last, every one a full point cloud.
    let particles: Vec<&Raw> = on(&messages, "/particles").collect();
    assert_eq!(particles.len(), seen.frames.len());
    assert!(particles.len() >= 3);
    assert_eq!(particles[0].log_time, 1_000_000_000);
    assert_eq!(particles.last().unwrap().log_time, log_time(last.t));
    for (raw, frame) in particles.iter().zip(&seen.frames) {
        assert_eq!(raw.sequence as u64, frame.step);
        let cloud = PointCloud::decode(&raw.data[..]).unwrap();
        assert_eq!(cloud.frame_id, layout::FRAME_ID);
        assert_eq!(cloud.point_stride, 88);
        assert_eq!(cloud.data.len(), N * 88);
        let names: Vec<&str> = cloud.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, layout::POINT_FIELDS);
        for (k, f) in cloud.fields.iter().enumerate() {
            assert_eq!(f.offset, 8 * k as u32);
            assert_eq!(f.r#type, 8, "FLOAT64");
        }
        let pose = cloud.pose.unwrap();
        let q = pose.orientation.unwrap();
        assert_eq!((q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0, 1.0));
        let p = pose.position.unwrap();
        assert_eq!((p.x, p.y, p.z), (0.0, 0.0, 0.0));
        let ts = cloud.timestamp.unwrap();
        assert_eq!(ts.total_nanos(), log_time(frame.t) - 1_000_000_000);
        // Particle 7's position, density and mass, bit for bit.
        let at = |i: usize, k: usize| {
            let at = i * 88 + 8 * k;
            f64::from_le_bytes(cloud.data[at..at + 8].try_into().unwrap())
        };
        assert_eq!(at(7, 0), frame.x[7][0]);
        assert_eq!(at(7, 1), 0.0, "absent axes are 0");
        assert_eq!(at(7, 6), frame.rho[7]);
        assert_eq!(at(7, 10), frame.m[7]);
    }
    assert_eq!(
        on(&messages, "/boundary").count(),
        0,
        "a periodic gas has no wall particles"
    );

    // Status: running first, succeeded last, and the last message of the file.
    let statuses: Vec<(u32, StatusRecord)> = on(&messages, "/status")
        .map(|m| (m.sequence, serde_json::from_slice(&m.data).unwrap()))
        .collect();
    assert_eq!(statuses.len(), 2);
    assert_eq!(statuses[0].1.status, JobStatus::Running);
    assert_eq!(statuses[1].1.status, JobStatus::Succeeded);
    assert_eq!((statuses[0].0, statuses[1].0), (0, 1));
    assert_eq!(messages.last().unwrap().topic, "/status");

    // Our reader gives back exactly what the run produced.
    let r = recording::read(&path).unwrap();
    assert_eq!(r.case_json.as_deref(), Some(CASE));
    assert_eq!(r.diagnostics, seen.diagnostics);
    assert_eq!(
        r.frames, seen.frames,
        "frames round-trip, step and exact t included"
    );
    assert!(r.boundary.is_empty());
    assert_eq!(r.statuses.last(), seen.statuses.last());
    assert_eq!(r.statuses.len(), 2);

    // The streaming form delivers the same, in file order with its log_times, and stops early.
    let mut times = Vec::new();
    let tail = recording::for_each_message(&path, |t, m| {
        times.push((t, matches!(m, Message::Case(_))));
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(tail, Tail::Complete);
    assert_eq!(times.len(), messages.len() + 1);
    assert!(times[0].1, "the case comes first");
    let mut count = 0;
    let tail = recording::for_each_message(&path, |_, _| {
        count += 1;
        if count == 3 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert_eq!((tail, count), (Tail::Stopped, 3));
}

/// Runs `runner/tests/read_mcap.py` (PyPI's `mcap` and `mcap-protobuf-support`) on `path`
/// with `args`; required when `SPH_REQUIRE_PYTHON` is set, skipped with a note otherwise.
fn python_reads(path: &Path, args: &[String]) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/read_mcap.py");
    let required = std::env::var_os("SPH_REQUIRE_PYTHON").is_some();
    let python = std::env::var("SPH_PYTHON").unwrap_or_else(|_| "python3".into());
    let run = std::process::Command::new(&python)
        .arg(&script)
        .arg(path)
        .args(args)
        .output();
    match run {
        Ok(o) if o.status.success() => println!("{}", String::from_utf8_lossy(&o.stdout)),
        Ok(o) if required => panic!(
            "python reader failed: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) if required => panic!("{python}: {e}"),
        _ => eprintln!("note: python mcap readers not available; interop check skipped"),
    }
}

/// A preset of `cases/`, as submitted.
fn preset(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../cases/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// Records `steps` steps of `case_json` at `path`; returns the outcome's wall particle count.
fn record_steps(path: &Path, case_json: &str, steps: u64) -> usize {
    let case = sph_proto::parse_case(case_json, &Default::default()).expect("valid case");
    let outcome = run_job(
        JobSpec {
            stop_after_steps: Some(steps),
            start: sph_runner::Start::Fresh,
            checkpoints: None,
            case: &case,
            case_json,
            recording: Some(path),
        },
        &mut sph_runner::Quiet,
    );
    assert_eq!(outcome.status.status, JobStatus::Succeeded, "{outcome:?}");
    outcome.summary.unwrap().wall_particles
}

#[test]
fn the_wall_particles_are_recorded_at_t0_with_their_velocity() {
    let dir = tempfile::tempdir().unwrap();

    // The tank of the dam break: the layers its `solid` faces generate.
    let path = dir.path().join("dam_break.mcap");
    let walls = record_steps(&path, &preset("dam_break_2d"), 3);
    assert_eq!(walls, 1620, "the tank's wall particles");
    let messages = raw_messages(&std::fs::read(&path).unwrap());
    let boundary: Vec<&Raw> = on(&messages, "/boundary").collect();
    assert_eq!(boundary.len(), 1, "walls that never move are recorded once");
    assert_eq!(
        (boundary[0].sequence, boundary[0].log_time),
        (0, log_time(0.0))
    );
    let cloud = PointCloud::decode(&boundary[0].data[..]).unwrap();
    assert_eq!(cloud.data.len(), walls * 88);
    let r = recording::read(&path).unwrap();
    assert_eq!(r.boundary.len(), 1);
    let tank = &r.boundary[0];
    assert_eq!((tank.step, tank.t, tank.x.len()), (0, 0.0, walls));
    let dx = 1.0 / 33.0;
    for i in 0..walls {
        let [x, y, z] = tank.x[i];
        // Outside the tank [0, 4]², within its ⌈2 × 1.3⌉ = 3 layers, in the plane.
        let outside = !(0.0..=4.0).contains(&x) || !(0.0..=4.0).contains(&y);
        assert!(outside && x > -3.0 * dx && y > -3.0 * dx && z == 0.0, "{i}");
        assert_eq!(tank.v[i], [0.0; 3]);
        // The state Adami's extrapolation gave them: a wall pushes, never pulls.
        assert!(tank.rho[i] >= 1000.0 && tank.rho[i] < 1001.0, "{i}");
        assert!(tank.p[i] >= 0.0, "{i}");
        assert!((tank.m[i] - 1000.0 * dx * dx).abs() < 1e-9, "{i}");
    }
    python_reads(&path, &["--boundary".into(), walls.to_string()]);

    // The lid-driven cavity: wall blocks, the lid sliding along itself at 1 m/s.
    let path = dir.path().join("cavity.mcap");
    let walls = record_steps(&path, &preset("lid_driven_cavity_2d"), 2);
    let r = recording::read(&path).unwrap();
    assert_eq!(r.boundary.len(), 1);
    let cavity = &r.boundary[0];
    assert_eq!(cavity.x.len(), walls);
    let lid = (0..walls).filter(|&i| cavity.x[i][1] > 1.0).count();
    assert_eq!(lid, 56 * 3, "the lid block's particles");
    for i in 0..walls {
        let moving = cavity.x[i][1] > 1.0;
        let v = if moving { [1.0, 0.0, 0.0] } else { [0.0; 3] };
        assert_eq!(cavity.v[i], v, "wall particle {i} at {:?}", cavity.x[i]);
    }
    python_reads(&path, &["--boundary".into(), walls.to_string()]);
}

fn diagnostics(step: u64, t: f64) -> DiagnosticsRecord {
    let r: DiagnosticsRecord = serde_json::from_value(serde_json::json!({
        "step": step, "t": t, "dt": 1e-3, "kinetic_energy": 1.0, "internal_energy": 2.0,
        "potential_energy": 0.0, "total_energy": 3.0,
        "momentum": {"x": 0.0, "y": 0.0, "z": 0.0},
        "angular_momentum": {"x": 0.0, "y": 0.0, "z": 0.0},
        "mass": 1.0, "mean_neighbours": 5.0, "max_neighbours": 6
    }))
    .unwrap();
    r
}

fn frame(step: u64, t: f64, n: usize) -> Frame<'static> {
    Frame {
        step,
        t,
        x: (0..n).map(|i| [i as f64, 0.5, -1.0]).collect(),
        v: vec![[0.25, 0.0, 0.0]; n].into(),
        rho: vec![1.0; n].into(),
        p: vec![t; n].into(),
        u: vec![2.5; n].into(),
        h: vec![0.02; n].into(),
        m: vec![1e-3; n].into(),
    }
}

fn status(status: JobStatus, step: u64, t: f64) -> StatusRecord {
    StatusRecord {
        status,
        step,
        t,
        error: None,
    }
}

/// A recovered file: readable by the `mcap` crate and strictly by ours, log_time ordered.
fn check_recovered(path: &Path) -> recording::Recording {
    let bytes = std::fs::read(path).unwrap();
    let messages = raw_messages(&bytes);
    for pair in messages.windows(2) {
        assert!(pair[0].log_time <= pair[1].log_time);
    }
    assert_eq!(messages.last().unwrap().topic, "/status");
    mcap::Summary::read(&bytes).unwrap().expect("a summary");
    recording::read(path).unwrap()
}

/// Cuts the finished recording at `full_path` at many points, recovers each cut and checks it:
/// a readable file with a prefix of the run, ending in `failed`/"interrupted" unless the cut
/// spared the terminal status. Returns the number of steps recovered per cut, by cut.
fn recover_cuts(dir: &Path, full_path: &Path, cuts: usize) -> Vec<(usize, usize)> {
    let full = recording::read(full_path).unwrap();
    let bytes = std::fs::read(full_path).unwrap();
    let mut at: Vec<usize> = vec![0, 5, 8, 20, 100, bytes.len() - 1, bytes.len()];
    at.extend((1..cuts).map(|k| bytes.len() * k / cuts));
    at.sort();
    at.dedup();
    let mut steps = Vec::new();
    for cut in at {
        let final_path = dir.join(format!("cut{cut}.mcap"));
        let partial = partial_path(&final_path);
        std::fs::write(&partial, &bytes[..cut]).unwrap();
        let recovered = recording::recover(&partial, "interrupted").unwrap();
        assert_eq!(recovered.path, final_path);
        assert!(!partial.exists(), "the partial is removed");
        let r = check_recovered(&final_path);
        let n = r.diagnostics.len();
        assert_eq!(r.diagnostics, full.diagnostics[..n], "cut {cut}: a prefix");
        assert_eq!(
            r.frames,
            full.frames[..r.frames.len()],
            "cut {cut}: a prefix"
        );
        assert_eq!(r.boundary, full.boundary[..r.boundary.len()], "cut {cut}");
        let last = r.statuses.last().unwrap();
        assert_eq!(last, &recovered.status);
        if recovered.appended {
            assert_eq!(last.status, JobStatus::Failed, "cut {cut}");
            assert_eq!(last.error.as_deref(), Some("interrupted"));
            if let Some(d) = r.diagnostics.last() {
                assert_eq!((last.step, last.t), (d.step, d.t));
            }
            let before = &r.statuses[..r.statuses.len() - 1];
            assert_eq!(before, &full.statuses[..before.len()], "cut {cut}");
        } else {
            // Cut after the terminal status (in the summary section): the run had finished.
            assert_eq!(last, full.statuses.last().unwrap(), "cut {cut}");
            assert_eq!(r, full, "cut {cut}");
        }
        if cut >= bytes.len() - 1 {
            assert!(!recovered.appended, "cut {cut}: only the end is missing");
        }
        if cut < 100 {
            assert!(recovered.appended, "cut {cut}");
            assert!(r.diagnostics.is_empty() && r.case_json.is_none());
        }
        steps.push((cut, n));
    }
    for pair in steps.windows(2) {
        assert!(pair[0].1 <= pair[1].1, "a longer cut never recovers less");
    }
    steps
}

#[test]
fn recovery_of_a_run_cut_anywhere() {
    let dir = tempfile::tempdir().unwrap();
    let full_path = dir.path().join("full.mcap");
    let seen = record(&full_path);
    let steps = recover_cuts(dir.path(), &full_path, 16);
    // The run is short: one chunk holds all its messages, so a cut recovers all or nothing.
    assert!(steps.iter().filter(|s| s.1 == 0).count() >= 8, "{steps:?}");
    assert_eq!(steps.last().unwrap().1, seen.diagnostics.len());
}

#[test]
fn recovery_of_a_many_chunk_recording_cut_anywhere() {
    let dir = tempfile::tempdir().unwrap();
    let full_path = dir.path().join("chunks.mcap");
    let mut rec = Recorder::create(&full_path, CASE).unwrap();
    rec.status(&status(JobStatus::Running, 0, 0.0)).unwrap();
    rec.boundary(&frame(0, 0.0, 10)).unwrap();
    for step in 0..=200u64 {
        let t = step as f64 * 1e-3;
        rec.diagnostics(&diagnostics(step, t)).unwrap();
        if step % 25 == 0 {
            rec.particles(&frame(step, t, 200)).unwrap();
        }
        if step % 10 == 9 {
            rec.flush().unwrap(); // a chunk every 10 steps
        }
    }
    rec.status(&status(JobStatus::Succeeded, 200, 0.2)).unwrap();
    rec.finish().unwrap();
    let steps = recover_cuts(dir.path(), &full_path, 40);
    let mut distinct: Vec<usize> = steps.iter().map(|s| s.1).collect();
    distinct.dedup();
    assert!(distinct.len() >= 10, "prefixes of many lengths: {steps:?}");
    for (cut, n) in &steps {
        assert!(
            *n == 201 || n % 10 == 0,
            "cut {cut}: whole chunks only, {n} steps"
        );
    }
}

#[test]
fn recovery_of_a_partial_copied_mid_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("live.mcap");
    let mut rec = Recorder::create(&path, CASE).unwrap();
    rec.status(&status(JobStatus::Running, 0, 0.0)).unwrap();
    rec.boundary(&frame(0, 0.0, 10)).unwrap();
    let mut snapshot = None;
    for step in 0..=300u64 {
        let t = step as f64 * 1e-3;
        rec.diagnostics(&diagnostics(step, t)).unwrap();
        if step % 20 == 0 {
            rec.particles(&frame(step, t, 500)).unwrap();
        }
        if step % 50 == 0 {
            rec.flush().unwrap();
        }
        if step == 120 {
            // What a crash now would leave: only what was flushed (step 100) is in the file,
            // unless the flusher ran in between.
            let copy = dir.path().join("crashed.mcap.partial");
            std::fs::copy(rec.partial_path(), &copy).unwrap();
            snapshot = Some(copy);
        }
    }
    rec.status(&status(JobStatus::Succeeded, 300, 0.3)).unwrap();
    rec.finish().unwrap();

    let copy = snapshot.unwrap();
    let mut lenient = Vec::new();
    let tail = recording::for_each_message_lenient(&copy, |_, m| {
        lenient.push(m);
        ControlFlow::Continue(())
    })
    .unwrap();
    assert!(matches!(tail, Tail::Truncated { .. }), "{tail:?}");
    assert!(
        recording::read(&copy).is_err(),
        "a strict read refuses a partial"
    );

    let recovered = recording::recover(&copy, "interrupted").unwrap();
    assert_eq!(recovered.path, dir.path().join("crashed.mcap"));
    assert!(recovered.appended);
    let r = check_recovered(&recovered.path);
    let n = r.diagnostics.len();
    assert!((101..=121).contains(&n), "{n} steps recovered");
    for (i, d) in r.diagnostics.iter().enumerate() {
        assert_eq!(d, &diagnostics(i as u64, i as f64 * 1e-3));
    }
    assert_eq!(r.case_json.as_deref(), Some(CASE));
    assert_eq!(r.boundary, vec![frame(0, 0.0, 10)]);
    assert_eq!(r.frames.len(), (n - 1) / 20 + 1);
    for f in &r.frames {
        assert_eq!(f, &frame(f.step, f.step as f64 * 1e-3, 500));
    }
    let statuses: Vec<JobStatus> = r.statuses.iter().map(|s| s.status).collect();
    assert_eq!(statuses, vec![JobStatus::Running, JobStatus::Failed]);
    let last = r.statuses.last().unwrap();
    assert_eq!(last.error.as_deref(), Some("interrupted"));
    assert_eq!(last.step, n as u64 - 1);

    // The finished recording itself is intact.
    let whole = recording::read(&path).unwrap();
    assert_eq!(whole.diagnostics.len(), 301);
    assert_eq!(whole.frames.len(), 16);
    assert_eq!(whole.statuses.last().unwrap().status, JobStatus::Succeeded);
}

#[test]
fn a_dropped_recorder_leaves_a_recoverable_partial() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dropped.mcap");
    {
        let mut rec = Recorder::create(&path, CASE).unwrap();
        rec.status(&status(JobStatus::Running, 0, 0.0)).unwrap();
        for step in 0..5 {
            rec.diagnostics(&diagnostics(step, step as f64 * 0.1))
                .unwrap();
        }
    }
    assert!(!path.exists());
    let partial = partial_path(&path);
    let recovered: PathBuf = recording::recover_partial(&partial, "interrupted").unwrap();
    assert_eq!(recovered, path);
    let r = check_recovered(&path);
    assert_eq!(r.diagnostics.len(), 5);
    let last = r.statuses.last().unwrap();
    assert_eq!(
        (last.status, last.step, last.error.as_deref()),
        (JobStatus::Failed, 4, Some("interrupted"))
    );
    // Not a partial: refused, nothing touched.
    assert!(recording::recover_partial(&path, "x").is_err());
    assert!(path.exists());
}

#[test]
fn log_time_never_decreases_and_steps_are_sequences() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("clamp.mcap");
    let mut rec = Recorder::create(&path, "{}").unwrap();
    rec.diagnostics(&diagnostics(0, 0.5)).unwrap();
    rec.particles(&frame(7, 0.25, 3)).unwrap(); // goes back in time
    rec.status(&status(JobStatus::Failed, 0, 0.0)).unwrap();
    rec.diagnostics(&diagnostics(1, 0.75)).unwrap();
    rec.finish().unwrap();
    let messages = raw_messages(&std::fs::read(&path).unwrap());
    let times: Vec<u64> = messages.iter().map(|m| m.log_time).collect();
    assert_eq!(
        times,
        vec![log_time(0.5), log_time(0.5), log_time(0.5), log_time(0.75)]
    );
    let r = recording::read(&path).unwrap();
    assert_eq!(r.frames[0].step, 7);
    assert_eq!(
        r.frames[0].t, 0.25,
        "the timestamp keeps the frame's own time"
    );
}

#[test]
fn unflushed_data_reaches_the_file_within_the_flush_interval() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("slow.mcap");
    let mut rec = Recorder::create(&path, CASE).unwrap();
    rec.diagnostics(&diagnostics(0, 0.0)).unwrap();
    let steps_on_disk = || {
        let mut steps = 0;
        recording::for_each_message_lenient(&partial_path(&path), |_, m| {
            if matches!(m, Message::Diagnostics(_)) {
                steps += 1;
            }
            ControlFlow::Continue(())
        })
        .unwrap();
        steps
    };
    // A long engine step: nothing more is written, yet step 0 reaches the file.
    std::thread::sleep(FLUSH_INTERVAL + Duration::from_millis(800));
    assert_eq!(steps_on_disk(), 1);
    rec.diagnostics(&diagnostics(1, 0.1)).unwrap();
    assert_eq!(steps_on_disk(), 1, "step 1 is still in memory");
    std::thread::sleep(FLUSH_INTERVAL + Duration::from_millis(800));
    assert_eq!(steps_on_disk(), 2);
    rec.finish().unwrap();
}
