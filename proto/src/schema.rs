//! The JSON Schema of the case document, generated from [`CaseSpec`].
//!
//! The same schema is committed as `proto/case.schema.json` (a test keeps the two in sync;
//! run it with `UPDATE_SCHEMA=1` to rewrite the file) and served at `GET /v1/schema/case`.

use crate::case_spec::CaseSpec;

/// The JSON Schema (draft-07) of [`CaseSpec`], with every field's description and default.
pub fn case_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(CaseSpec);
    // A RootSchema is plain data: serialising it to a Value cannot fail.
    serde_json::to_value(schema).expect("a JSON Schema serialises to JSON")
}

/// [`case_schema`] as the pretty-printed text of `proto/case.schema.json`, newline-terminated.
pub fn case_schema_text() -> String {
    let mut text =
        serde_json::to_string_pretty(&case_schema()).expect("a JSON value serialises to text");
    text.push('\n');
    text
}
