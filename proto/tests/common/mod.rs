//! Helpers shared by the bad-case tests.
#![allow(dead_code)]

use serde_json::Value;
use sph_proto::{parse_case, CaseError, FieldError, Limits};

fn preset(name: &str) -> Value {
    let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `cases/sod_1d.json` as a JSON value to break.
pub fn sod_1d() -> Value {
    preset("sod_1d")
}

/// `cases/sod_2d.json` as a JSON value to break.
pub fn sod_2d() -> Value {
    preset("sod_2d")
}

/// The problems reported for a case that must be refused.
pub fn errors(case: &Value) -> Vec<FieldError> {
    match parse_case(&case.to_string(), &Limits::default()) {
        Ok(_) => panic!("accepted a bad case: {case}"),
        Err(e) => e.errors(),
    }
}

/// Asserts the case is refused with exactly one problem, at `pointer`, mentioning `phrase`.
#[track_caller]
pub fn refused(case: Value, pointer: &str, phrase: &str) {
    let errors = errors(&case);
    assert_eq!(errors.len(), 1, "expected one error, got {errors:#?}");
    assert_eq!(errors[0].pointer, pointer, "{errors:#?}");
    assert!(
        errors[0].detail.contains(phrase),
        "{:?} does not contain {phrase:?}",
        errors[0].detail
    );
}

/// Asserts the text is refused as malformed JSON at `pointer`, mentioning `phrase`.
#[track_caller]
pub fn malformed(case: &str, pointer: &str, phrase: &str) {
    match parse_case(case, &Limits::default()) {
        Err(CaseError::Json { pointer: p, detail }) => {
            assert_eq!(p, pointer, "{detail}");
            assert!(detail.contains(phrase), "{detail:?} lacks {phrase:?}");
        }
        other => panic!("expected CaseError::Json, got {other:?}"),
    }
}
