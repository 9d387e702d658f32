//! `proto/case.schema.json` is the schema generated from `CaseSpec`.
//! Run with `UPDATE_SCHEMA=1` to rewrite the committed file.

use sph_proto::{case_schema, case_schema_text};

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/case.schema.json");

#[test]
fn committed_schema_is_in_sync() {
    let generated = case_schema_text();
    if std::env::var_os("UPDATE_SCHEMA").is_some_and(|v| v == "1") {
        std::fs::write(PATH, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(PATH).unwrap_or_default();
    assert!(
        committed == generated,
        "{PATH} is out of date: rerun with UPDATE_SCHEMA=1 cargo test -p sph-proto --test schema"
    );
}

#[test]
fn schema_documents_keys_and_defaults() {
    let schema = case_schema();
    let root = &schema["properties"];
    assert_eq!(schema["additionalProperties"], false);
    for key in ["name", "dimension", "domain", "particles", "time"] {
        assert!(
            schema["required"].as_array().unwrap().contains(&key.into()),
            "{key} required"
        );
        assert!(root[key]["description"].is_string() || root[key]["allOf"].is_array());
    }
    let time = &schema["definitions"]["TimeSpec"]["properties"];
    assert_eq!(time["cfl"]["default"], 0.3);
    assert_eq!(time["max_steps"]["default"], 10_000_000);
    let block = &schema["definitions"]["BlockSpec"];
    assert!(block["properties"]["box"].is_object());
    assert_eq!(block["additionalProperties"], false);
}

#[test]
fn every_property_has_a_description() {
    let schema = case_schema();
    let root = ("CaseSpec".to_string(), schema.clone());
    let definitions = schema["definitions"].as_object().unwrap().clone();
    for (name, def) in std::iter::once(root).chain(definitions) {
        if let Some(props) = def["properties"].as_object() {
            for (key, prop) in props {
                assert!(
                    prop["description"].is_string(),
                    "{name}.{key} has no description"
                );
            }
        }
    }
}
