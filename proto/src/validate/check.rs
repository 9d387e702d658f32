//! The error collector and the small checks every validation rule is made of.
//!
//! Each check records a [`FieldError`] when it fails and returns `Some(value)` only when the
//! value is acceptable, so callers build domain values from `Option`s and never look twice.

use crate::error::FieldError;

/// Collects every problem found in a case.
#[derive(Debug, Default)]
pub(crate) struct Checker {
    pub(crate) errors: Vec<FieldError>,
}

impl Checker {
    /// Records a problem at `pointer`.
    pub(crate) fn push(&mut self, pointer: impl Into<String>, detail: impl Into<String>) {
        self.errors.push(FieldError::new(pointer, detail));
    }

    /// `value` is finite.
    pub(crate) fn finite(&mut self, pointer: &str, value: f64) -> Option<f64> {
        if value.is_finite() {
            Some(value)
        } else {
            self.push(pointer, format!("must be finite, got {value}"));
            None
        }
    }

    /// `value` is finite and `> 0`.
    pub(crate) fn positive(&mut self, pointer: &str, value: f64) -> Option<f64> {
        self.greater(pointer, value, 0.0)
    }

    /// `value` is finite and `> bound`.
    pub(crate) fn greater(&mut self, pointer: &str, value: f64, bound: f64) -> Option<f64> {
        let value = self.finite(pointer, value)?;
        if value > bound {
            Some(value)
        } else {
            self.push(pointer, format!("must be > {bound}, got {value}"));
            None
        }
    }

    /// `value` is finite and `≥ 0`.
    pub(crate) fn non_negative(&mut self, pointer: &str, value: f64) -> Option<f64> {
        let value = self.finite(pointer, value)?;
        if value >= 0.0 {
            Some(value)
        } else {
            self.push(pointer, format!("must be ≥ 0, got {value}"));
            None
        }
    }

    /// `value` is finite and in `(low, high]` (or `[low, high]` when `closed_low`).
    pub(crate) fn within(
        &mut self,
        pointer: &str,
        value: f64,
        (low, high): (f64, f64),
        closed_low: bool,
    ) -> Option<f64> {
        let value = self.finite(pointer, value)?;
        let above = if closed_low {
            value >= low
        } else {
            value > low
        };
        if above && value <= high {
            Some(value)
        } else {
            let open = if closed_low { '[' } else { '(' };
            self.push(
                pointer,
                format!("must be in {open}{low}, {high}], got {value}"),
            );
            None
        }
    }

    /// `len` is the case's dimension (unknown when the dimension itself is invalid).
    pub(crate) fn length(&mut self, pointer: &str, len: usize, dimension: Option<usize>) -> bool {
        match dimension {
            Some(d) if d == len => true,
            Some(d) => {
                let entries = if d == 1 { "entry" } else { "entries" };
                self.push(
                    pointer,
                    format!("must have {d} {entries} (dimension), got {len}"),
                );
                false
            }
            None => false,
        }
    }

    /// A vector of `dimension` finite entries.
    pub(crate) fn vector(
        &mut self,
        pointer: &str,
        values: &[f64],
        dimension: Option<usize>,
    ) -> Option<Vec<f64>> {
        let mut ok = self.length(pointer, values.len(), dimension);
        for (i, &v) in values.iter().enumerate() {
            ok &= self.finite(&format!("{pointer}/{i}"), v).is_some();
        }
        ok.then(|| values.to_vec())
    }

    /// `min < max` on every axis of an already checked box; `what` names it in the message.
    pub(crate) fn non_empty(
        &mut self,
        pointer: &str,
        what: &str,
        min: &[f64],
        max: &[f64],
    ) -> bool {
        let mut ok = true;
        for (axis, (lo, hi)) in min.iter().zip(max).enumerate() {
            if lo >= hi {
                self.push(
                    pointer,
                    format!("{what} is empty along axis {axis}: min {lo} ≥ max {hi}"),
                );
                ok = false;
            }
        }
        ok
    }
}

/// Whether every check of `checks` (each a checked value, `None` when it was refused) passed:
/// a rule that only checks its part of the case returns the part as given when this holds.
pub(crate) fn passed(checks: &[Option<f64>]) -> bool {
    checks.iter().all(Option::is_some)
}
