//! The recording of a job submitted to a real server, read back with the `mcap` crate, and the
//! same layout from `sph run -o FILE.mcap`.

use sph_e2e as common;

use std::collections::BTreeMap;
use std::path::Path;

use sph_proto::mcap_layout as layout;

/// Per topic: (message encoding, schema name, schema encoding, messages).
type Channels = BTreeMap<String, (String, String, String, usize)>;

fn channels(bytes: &[u8]) -> (Channels, Vec<u64>) {
    let mut ch = Channels::new();
    let mut times = vec![];
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let schema = m
            .channel
            .schema
            .as_ref()
            .map(|s| (s.name.clone(), s.encoding.clone()))
            .unwrap_or_default();
        let e = ch.entry(m.channel.topic.clone()).or_insert((
            m.channel.message_encoding.clone(),
            schema.0,
            schema.1,
            0,
        ));
        e.3 += 1;
        times.push(m.log_time);
    }
    (ch, times)
}

fn check_layout(path: &Path, particles: usize) -> sph_runner::recording::Recording {
    let bytes = std::fs::read(path).unwrap();
    let (ch, times) = channels(&bytes);
    let d = &ch[layout::DIAGNOSTICS_TOPIC];
    assert_eq!(
        (d.0.as_str(), d.1.as_str(), d.2.as_str()),
        ("json", layout::DIAGNOSTICS_SCHEMA, "jsonschema")
    );
    let p = &ch[layout::PARTICLES_TOPIC];
    assert_eq!(
        (p.0.as_str(), p.1.as_str(), p.2.as_str()),
        ("protobuf", layout::POINT_CLOUD_SCHEMA, "protobuf")
    );
    assert_eq!(ch[layout::STATUS_TOPIC].0, "json");
    assert!(
        times.windows(2).all(|w| w[0] <= w[1]),
        "log_time goes backwards"
    );
    assert!(
        times.iter().all(|&t| t >= layout::LOG_TIME_OFFSET_NS),
        "a log_time before the 1 s offset"
    );

    let rec = sph_runner::recording::read(path).unwrap();
    let steps: Vec<u64> = rec.diagnostics.iter().map(|d| d.step).collect();
    assert_eq!(
        steps,
        (0..steps.len() as u64).collect::<Vec<_>>(),
        "one diagnostics message per step"
    );
    assert_eq!(d.3, steps.len());
    assert!(rec.frames.len() >= 2);
    for f in &rec.frames {
        assert_eq!(f.x.len(), particles, "a frame of {} particles", f.x.len());
    }
    assert_eq!(rec.frames[0].t, 0.0);
    assert_eq!(
        rec.statuses.last().unwrap().status,
        sph_proto::JobStatus::Succeeded
    );
    // The case travels with the recording.
    let case =
        sph_proto::parse_case(rec.case_json.as_deref().unwrap(), &Default::default()).unwrap();
    assert_eq!(case.particle_count(), particles);
    rec
}

#[test]
fn a_server_recording_has_the_layout_and_meets_the_sod_bar() {
    let server = common::Server::start();
    let job = server.submit(&common::preset("sod_1d"));
    let done = server.wait(&job.id);
    assert_eq!(
        done.status,
        sph_proto::JobStatus::Succeeded,
        "{:?}",
        done.error
    );
    let path = server.download(&job.id);
    let rec = check_layout(&path, 450);

    // The final frame, read back from the file, meets the issue #2 bar.
    let case =
        sph_proto::parse_case(rec.case_json.as_deref().unwrap(), &Default::default()).unwrap();
    let Some(sph_runner::reference::CaseReference::ShockTube(tube)) =
        sph_runner::reference::CaseReference::from_case(&case).unwrap()
    else {
        panic!("sod_1d declares a shock tube");
    };
    let last = rec.frames.last().unwrap();
    assert!((last.t - 0.2).abs() < 1e-12);
    let e = tube.errors(last);
    assert!(
        e.l1_density <= 0.0045,
        "L1(ρ) of the recorded final frame: {}",
        e.l1_density
    );

    // NDJSON diagnostics endpoint: the same steps as the recording.
    let ndjson = reqwest::blocking::get(format!("{}/v1/jobs/{}/diagnostics", server.url, job.id))
        .unwrap()
        .text()
        .unwrap();
    assert_eq!(ndjson.lines().count(), rec.diagnostics.len());

    // Python readers from PyPI open it too, when CI asks for it.
    python_reads(&path, 450);
}

/// Runs `runner/tests/read_mcap.py` (PyPI's mcap readers). Required when `SPH_REQUIRE_PYTHON`
/// is set (CI installs the packages); skipped with a note otherwise.
fn python_reads(path: &Path, particles: usize) {
    let script = common::repo().join("runner/tests/read_mcap.py");
    let required = std::env::var_os("SPH_REQUIRE_PYTHON").is_some();
    let python = std::env::var("SPH_PYTHON").unwrap_or_else(|_| "python3".into());
    let run = std::process::Command::new(&python)
        .arg(&script)
        .arg(path)
        .args(["--particles", &particles.to_string()])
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
