//! `sph-validation`: the physics validation tests (`tests/`) — every preset and numerical
//! option run through validation, the runner and the engine against its reference solution
//! (exact, series or measured), the extreme presets and hostile parameters. This library is
//! only what those tests share: loading the presets in `cases/` and reading a run's reference
//! report.

/// The path of preset `name` (e.g. `"sod_1d"` or `"extreme/toro_3"`).
pub fn preset_path(name: &str) -> String {
    format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

/// Preset `name` as JSON, for tests that edit it.
pub fn preset_json(name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(preset_path(name)).unwrap()).unwrap()
}

/// Preset `name`, validated.
pub fn preset_case(name: &str) -> sph_proto::Case {
    sph_proto::parse_case(
        &std::fs::read_to_string(preset_path(name)).unwrap(),
        &Default::default(),
    )
    .unwrap()
}

/// The error `name` of the reference report of run `s` (the preset must declare a reference).
pub fn reference_error(s: &sph_runner::RunSummary, name: &str) -> f64 {
    let report = s
        .reference
        .as_ref()
        .expect("the preset declares a reference");
    report
        .errors
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no error named {name}"))
        .1
}
