//! `sph study`: the cartesian product of variants of a case, each run and measured, so a user
//! sees what each setting buys (error against the reference versus wall time).

mod chart;
mod report;
mod variants;

pub use report::{fit_order, pareto_front, write_reports, StudyRow};
pub use variants::{expand, parse_vary, Variant, Vary};
