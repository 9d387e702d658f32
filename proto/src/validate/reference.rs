//! Validation of the reference (exact) solution a run is compared with.

use super::check::Checker;
use crate::case::{Domain, Reference, RiemannState};
use crate::case_spec::{ReferenceSpec, RiemannStateSpec};

/// Checks the reference against the dimension and the domain; resolves the default region.
pub(crate) fn reference(
    c: &mut Checker,
    spec: &ReferenceSpec,
    dimension: Option<usize>,
    domain: Option<&Domain>,
) -> Option<Reference> {
    match spec {
        ReferenceSpec::ShockTube {
            diaphragm,
            axis,
            left,
            right,
            region,
        } => {
            let p = "/reference/shock_tube";
            let axis = match dimension {
                Some(d) if *axis >= d => {
                    c.push(
                        format!("{p}/axis"),
                        format!("must be < dimension ({d}), got {axis}"),
                    );
                    None
                }
                Some(_) => Some(*axis),
                None => None,
            };
            let diaphragm = c.finite(&format!("{p}/diaphragm"), *diaphragm);
            let left = state(c, &format!("{p}/left"), left);
            let right = state(c, &format!("{p}/right"), right);
            let region = match region {
                Some([from, to]) => {
                    let from = c.finite(&format!("{p}/region/0"), *from);
                    let to = c.finite(&format!("{p}/region/1"), *to);
                    match (from, to) {
                        (Some(from), Some(to)) if from >= to => {
                            c.push(
                                format!("{p}/region"),
                                format!("must have from < to, got [{from}, {to}]"),
                            );
                            None
                        }
                        (Some(from), Some(to)) => Some(Some([from, to])),
                        _ => None,
                    }
                }
                None => Some(None),
            };
            // Placement along the axis needs a valid domain and axis.
            let (axis, domain) = (axis?, domain?);
            let (lo, hi) = (domain.min[axis], domain.max[axis]);
            let diaphragm = diaphragm.and_then(|x| {
                if lo < x && x < hi {
                    Some(x)
                } else {
                    c.push(
                        format!("{p}/diaphragm"),
                        format!(
                            "must lie strictly inside the domain along axis {axis} \
                             ({lo}, {hi}), got {x}"
                        ),
                    );
                    None
                }
            });
            let region = match region? {
                None => Some([lo, hi]),
                Some([from, to]) => {
                    let tol = 1e-9 * (hi - lo);
                    if from < lo - tol || to > hi + tol {
                        c.push(
                            format!("{p}/region"),
                            format!(
                                "must lie inside the domain along axis {axis} [{lo}, {hi}], \
                                 got [{from}, {to}]"
                            ),
                        );
                        None
                    } else {
                        Some([from, to])
                    }
                }
            };
            Some(Reference::ShockTube {
                diaphragm: diaphragm?,
                axis,
                left: left?,
                right: right?,
                region: region?,
            })
        }
    }
}

/// Density and pressure > 0, velocity finite.
fn state(c: &mut Checker, p: &str, spec: &RiemannStateSpec) -> Option<RiemannState> {
    let density = c.positive(&format!("{p}/density"), spec.density);
    let velocity = c.finite(&format!("{p}/velocity"), spec.velocity);
    let pressure = c.positive(&format!("{p}/pressure"), spec.pressure);
    Some(RiemannState {
        density: density?,
        velocity: velocity?,
        pressure: pressure?,
    })
}
