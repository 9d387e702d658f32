//! `sph study`: the cartesian product of variants of a case, each run and measured, so a user
//! sees what each setting buys (error against the reference versus wall time).

mod analysis;
mod chart;
mod report;
mod row;
mod variants;

pub use analysis::{fit_order, pareto_front};
pub use report::write_reports;
pub use row::StudyRow;
pub use variants::{expand, parse_vary, Variant, Vary};
