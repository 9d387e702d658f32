//! Validation of the reference (exact) solution a run is compared with.

use super::check::Checker;
use crate::case::{Case, Reference, ShockTube};
use crate::case_spec::{
    BlockKindSpec, DomainSpec, EosSpec, HydrostaticSpec, KelvinHelmholtzSpec, ReferenceSpec,
    RiemannStateSpec, ShockTubeSpec, VelocityFieldSpec,
};

/// Checks the reference against the dimension and the domain; resolves the shock tube's
/// default region. Every other reference keeps its spec, once its values are checked.
pub(crate) fn reference(
    c: &mut Checker,
    spec: &ReferenceSpec,
    dimension: Option<usize>,
    domain: Option<&DomainSpec>,
) -> Option<Reference> {
    match spec {
        // Checked as it is resolved, below.
        ReferenceSpec::ShockTube(_) => {}
        ReferenceSpec::Hydrostatic(h) => hydrostatic(c, h, dimension, domain)?,
        ReferenceSpec::DamBreak(d) => {
            let p = "/reference/dam_break";
            let dim = needs_dimension(c, p, "the dam break", dimension, 2..=3);
            let column_width = c.positive(&format!("{p}/column_width"), d.column_width);
            let column_height = c.positive(&format!("{p}/column_height"), d.column_height);
            dim.and(column_width).and(column_height)?;
        }
        ReferenceSpec::Poiseuille(f) => {
            let p = "/reference/poiseuille";
            let dim = needs_dimension(c, p, "plane Poiseuille flow", dimension, 2..=3);
            let body_force = non_zero(c, &format!("{p}/body_force"), f.body_force);
            let width = c.positive(&format!("{p}/width"), f.width);
            let axis = axis_of(c, p, f.axis, dimension);
            dim.and(body_force).and(width).and(axis)?;
        }
        ReferenceSpec::Couette(f) => {
            let p = "/reference/couette";
            let dim = needs_dimension(c, p, "plane Couette flow", dimension, 2..=3);
            let wall_velocity = non_zero(c, &format!("{p}/wall_velocity"), f.wall_velocity);
            let width = c.positive(&format!("{p}/width"), f.width);
            let axis = axis_of(c, p, f.axis, dimension);
            dim.and(wall_velocity).and(width).and(axis)?;
        }
        ReferenceSpec::TaylorGreen(tg) => {
            let p = "/reference/taylor_green";
            let dim = needs_dimension(c, p, "the Taylor–Green vortex", dimension, 2..=2);
            let u0 = c.positive(&format!("{p}/u0"), tg.u0);
            let reynolds = c.positive(&format!("{p}/reynolds"), tg.reynolds);
            dim.and(u0).and(reynolds)?;
        }
        ReferenceSpec::LidDrivenCavity(cavity) => {
            let p = "/reference/lid_driven_cavity";
            let dim = needs_dimension(c, p, "the lid-driven cavity", dimension, 2..=2);
            let reynolds = c.positive(&format!("{p}/reynolds"), cavity.reynolds);
            let lid_velocity = non_zero(c, &format!("{p}/lid_velocity"), cavity.lid_velocity);
            dim.and(reynolds).and(lid_velocity)?;
        }
        ReferenceSpec::Sedov(blast) => {
            let p = "/reference/sedov";
            let energy = c.positive(&format!("{p}/energy"), blast.energy);
            let density = c.positive(&format!("{p}/density"), blast.density);
            let centre = point_inside(c, &format!("{p}/centre"), &blast.centre, dimension, domain);
            energy.and(density).and(centre)?;
        }
        ReferenceSpec::Noh(noh) => {
            let p = "/reference/noh";
            let dim = needs_dimension(c, p, "the Noh implosion", dimension, 2..=3);
            let speed = c.positive(&format!("{p}/speed"), noh.speed);
            let density = c.positive(&format!("{p}/density"), noh.density);
            let centre = point_inside(c, &format!("{p}/centre"), &noh.centre, dimension, domain);
            dim.and(speed).and(density).and(centre)?;
        }
        ReferenceSpec::KelvinHelmholtz(kh) => kelvin_helmholtz(c, kh, dimension)?,
    }
    spec.clone()
        .try_map_shock_tube(|tube| shock_tube(c, &tube, dimension, domain))
}

/// The shock tube's values, placed along its axis in the domain; the region resolved.
fn shock_tube(
    c: &mut Checker,
    spec: &ShockTubeSpec,
    dimension: Option<usize>,
    domain: Option<&DomainSpec>,
) -> Option<ShockTube> {
    let ShockTubeSpec {
        diaphragm,
        axis,
        left,
        right,
        region,
    } = spec;
    let p = "/reference/shock_tube";
    let axis = axis_of(c, p, *axis, dimension);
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
    Some(ShockTube {
        diaphragm: diaphragm?,
        axis,
        left: left?,
        right: right?,
        region: region?,
    })
}

/// The free surface inside the domain along the vertical axis.
fn hydrostatic(
    c: &mut Checker,
    spec: &HydrostaticSpec,
    dimension: Option<usize>,
    domain: Option<&DomainSpec>,
) -> Option<()> {
    let p = "/reference/hydrostatic";
    let axis = axis_of(c, p, spec.axis, dimension);
    let surface = c.finite(&format!("{p}/surface"), spec.surface);
    let (axis, domain, surface) = (axis?, domain?, surface?);
    let (lo, hi) = (domain.min[axis], domain.max[axis]);
    let tol = 1e-9 * (hi - lo);
    if surface < lo - tol || surface > hi + tol {
        c.push(
            format!("{p}/surface"),
            format!("must lie inside the domain along axis {axis} [{lo}, {hi}], got {surface}"),
        );
        return None;
    }
    Some(())
}

/// A linear phase `0 ≤ t0 < t1` in 2D (its end against `time.end`: [`kelvin_helmholtz_needs`]).
fn kelvin_helmholtz(
    c: &mut Checker,
    spec: &KelvinHelmholtzSpec,
    dimension: Option<usize>,
) -> Option<()> {
    let p = "/reference/kelvin_helmholtz";
    let [t0, t1] = spec.linear_phase;
    let dim = needs_dimension(c, p, "the Kelvin–Helmholtz instability", dimension, 2..=2);
    let t0 = c.non_negative(&format!("{p}/linear_phase/0"), t0);
    let t1 = c.finite(&format!("{p}/linear_phase/1"), t1);
    dim?;
    let (t0, t1) = (t0?, t1?);
    if t0 >= t1 {
        c.push(
            format!("{p}/linear_phase"),
            format!("must have t0 < t1, got [{t0}, {t1}]"),
        );
        return None;
    }
    Some(())
}

/// What the Kelvin–Helmholtz reference needs from the rest of the case: the ideal gas, a fluid
/// block with `shear_layers`, and a linear phase that ends by `time.end`.
pub(crate) fn kelvin_helmholtz_needs(c: &mut Checker, case: &Case) {
    let Some(Reference::KelvinHelmholtz(KelvinHelmholtzSpec { linear_phase })) = &case.reference
    else {
        return;
    };
    let p = "/reference/kelvin_helmholtz";
    if !matches!(case.physics.eos, EosSpec::IdealGas { .. }) {
        c.push(p, "needs the ideal_gas equation of state");
    }
    let seeded = case.blocks.iter().any(|b| {
        b.kind == BlockKindSpec::Fluid
            && matches!(
                b.velocity_field,
                Some(VelocityFieldSpec::ShearLayers { .. })
            )
    });
    if !seeded {
        c.push(p, "needs a fluid block with a shear_layers velocity_field");
    }
    if linear_phase[1] > case.time.end * (1.0 + 1e-12) {
        c.push(
            format!("{p}/linear_phase/1"),
            format!(
                "must be at most time.end = {}, got {}",
                case.time.end, linear_phase[1]
            ),
        );
    }
}

/// A point of `dimension` finite entries inside the domain (up to 1e-9 of its extent).
fn point_inside(
    c: &mut Checker,
    pointer: &str,
    point: &[f64],
    dimension: Option<usize>,
    domain: Option<&DomainSpec>,
) -> Option<Vec<f64>> {
    let point = c.vector(pointer, point, dimension)?;
    let domain = domain?;
    for (k, &x) in point.iter().enumerate() {
        let (lo, hi) = (domain.min[k], domain.max[k]);
        let tol = 1e-9 * (hi - lo);
        if x < lo - tol || x > hi + tol {
            c.push(
                pointer,
                format!("must lie inside the domain: axis {k} is {x}, outside [{lo}, {hi}]"),
            );
            return None;
        }
    }
    Some(point)
}

/// `axis` (at `{p}/axis`) is less than the dimension.
fn axis_of(c: &mut Checker, p: &str, axis: usize, dimension: Option<usize>) -> Option<usize> {
    match dimension {
        Some(d) if axis >= d => {
            c.push(
                format!("{p}/axis"),
                format!("must be < dimension ({d}), got {axis}"),
            );
            None
        }
        Some(_) => Some(axis),
        None => None,
    }
}

/// The reference at `p` exists in the dimensions `allowed` only.
fn needs_dimension(
    c: &mut Checker,
    p: &str,
    what: &str,
    dimension: Option<usize>,
    allowed: std::ops::RangeInclusive<usize>,
) -> Option<()> {
    let d = dimension?;
    if allowed.contains(&d) {
        return Some(());
    }
    let (lo, hi) = (allowed.start(), allowed.end());
    let needed = if lo == hi {
        format!("dimension {lo}")
    } else {
        format!("dimension {lo} to {hi}")
    };
    c.push(
        p,
        format!("{what} reference needs {needed}, the case has dimension {d}"),
    );
    None
}

/// `value` is finite and not 0 (it scales the reference profile).
fn non_zero(c: &mut Checker, pointer: &str, value: f64) -> Option<f64> {
    let value = c.finite(pointer, value)?;
    if value == 0.0 {
        c.push(pointer, "must not be 0: it sets the scale of the reference");
        return None;
    }
    Some(value)
}

/// Density and pressure > 0, velocity finite.
fn state(c: &mut Checker, p: &str, spec: &RiemannStateSpec) -> Option<RiemannStateSpec> {
    let density = c.positive(&format!("{p}/density"), spec.density);
    let velocity = c.finite(&format!("{p}/velocity"), spec.velocity);
    let pressure = c.positive(&format!("{p}/pressure"), spec.pressure);
    Some(RiemannStateSpec {
        density: density?,
        velocity: velocity?,
        pressure: pressure?,
    })
}
