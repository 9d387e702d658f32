//! One row of a study: what a variant measured, and how its varied values are written.

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::Value;

/// What one variant measured.
#[derive(Debug, Clone, Serialize)]
pub struct StudyRow {
    pub index: usize,
    /// The varied keys and their values.
    pub params: Vec<(String, Value)>,
    /// `succeeded`, or why not.
    pub status: String,
    pub particles: Option<u64>,
    pub steps: Option<u64>,
    pub wall_seconds: Option<f64>,
    pub peak_rss_bytes: Option<u64>,
    pub energy_drift: Option<f64>,
    pub momentum_change: Option<f64>,
    /// Error norms against the case's reference (L1 and L∞ of the relevant fields).
    pub errors: BTreeMap<String, f64>,
    /// The norm the Pareto front and the convergence order use.
    pub primary_error: Option<String>,
    /// On the Pareto front of (wall time, primary error).
    pub pareto: bool,
}

impl StudyRow {
    pub fn primary(&self) -> Option<f64> {
        self.primary_error
            .as_ref()
            .and_then(|k| self.errors.get(k))
            .copied()
    }

    /// `|primary|`: what the Pareto front, the convergence fit and the charts compare, since
    /// some primary errors are signed (a shock radius or a decay rate too small is as wrong as
    /// one too large).
    pub fn primary_magnitude(&self) -> Option<f64> {
        self.primary().map(f64::abs)
    }
}

/// A varied value as the reports and the convergence groups write it: a string bare, anything
/// else as JSON.
pub fn compact(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        v => v.to_string(),
    }
}
