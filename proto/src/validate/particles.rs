//! Validation of the particle blocks: boxes, lattices, containment, overlap and the particle
//! budget.
//!
//! The particle count is computed in `f64` from the per-axis lattice counts before anything
//! is allocated, so an absurd spacing (`1e-12`) is a clear error, never an overflow or an
//! out-of-memory abort.

use super::check::{short, Checker};
use crate::case::{Block, Domain, Limits, Thermo};
use crate::case_spec::BlockSpec;

/// Relative tolerance of the lattice fit: `|n·spacing − extent| ≤ 1e-6·extent + 1e-9`.
const LATTICE_RTOL: f64 = 1e-6;
const LATTICE_ATOL: f64 = 1e-9;
/// Relative tolerance (of the domain extent) for containment and overlap.
const GEOMETRY_RTOL: f64 = 1e-9;

/// A block whose box and spacing passed their own checks.
struct Lattice {
    min: Vec<f64>,
    max: Vec<f64>,
}

/// Checks every block; returns them all only when every one is valid.
pub(crate) fn blocks(
    c: &mut Checker,
    specs: &[BlockSpec],
    dimension: Option<usize>,
    domain: Option<&Domain>,
    limits: &Limits,
) -> Option<Vec<Block>> {
    if specs.is_empty() {
        c.push("/particles", "must have at least 1 block, got 0");
        return None;
    }
    let mut lattices: Vec<Option<Lattice>> = Vec::with_capacity(specs.len());
    let mut blocks = Vec::with_capacity(specs.len());
    let mut total = 0.0_f64;
    let mut budget_ok = true;
    for (i, spec) in specs.iter().enumerate() {
        let p = format!("/particles/{i}");
        let region = boxed(c, &p, spec, dimension);
        let spacing = c.positive(&format!("{p}/spacing"), spec.spacing);
        let density = c.positive(&format!("{p}/density"), spec.density);
        let initial = thermo(c, &p, spec);
        let velocity = match &spec.velocity {
            Some(v) => c.vector(&format!("{p}/velocity"), v, dimension),
            None => dimension.map(|d| vec![0.0; d]),
        };
        let counts = match (&region, spacing) {
            (Some(l), Some(s)) => counts(c, &p, l, s, limits, &mut total, &mut budget_ok),
            _ => None,
        };
        if let (Some(l), Some(domain)) = (&region, domain) {
            inside(c, &p, l, domain);
            overlaps(c, &p, l, &lattices, domain);
        }
        if let (Some(l), Some(spacing), Some(counts), Some(density), Some(initial), Some(v)) =
            (&region, spacing, counts, density, initial, velocity)
        {
            blocks.push(Block {
                min: l.min.clone(),
                max: l.max.clone(),
                spacing,
                counts,
                density,
                initial,
                velocity: v,
            });
        }
        lattices.push(region);
    }
    if budget_ok && total > limits.max_particles as f64 {
        c.push(
            "/particles",
            format!(
                "would create {} particles in total, more than the limit {}",
                short(total),
                limits.max_particles
            ),
        );
    }
    (blocks.len() == specs.len()).then_some(blocks)
}

/// The block's box: `dimension` finite entries per corner, non-empty on every axis.
fn boxed(c: &mut Checker, p: &str, spec: &BlockSpec, dimension: Option<usize>) -> Option<Lattice> {
    let min = c.vector(&format!("{p}/box/min"), &spec.region.min, dimension);
    let max = c.vector(&format!("{p}/box/max"), &spec.region.max, dimension);
    let (min, max) = (min?, max?);
    c.non_empty(&format!("{p}/box"), "box", &min, &max)
        .then_some(Lattice { min, max })
}

/// Exactly one of pressure and internal energy, and it is > 0.
fn thermo(c: &mut Checker, p: &str, spec: &BlockSpec) -> Option<Thermo> {
    match (spec.pressure, spec.internal_energy) {
        (Some(pressure), None) => c
            .positive(&format!("{p}/pressure"), pressure)
            .map(Thermo::Pressure),
        (None, Some(u)) => c
            .positive(&format!("{p}/internal_energy"), u)
            .map(Thermo::InternalEnergy),
        (Some(_), Some(_)) => {
            c.push(
                p,
                "give exactly one of pressure or internal_energy, got both",
            );
            None
        }
        (None, None) => {
            c.push(
                p,
                "give exactly one of pressure or internal_energy, got neither",
            );
            None
        }
    }
}

/// Lattice points per axis, after checking the particle budget (in `f64`, before any
/// allocation) and that every extent is a whole number of spacings.
fn counts(
    c: &mut Checker,
    p: &str,
    l: &Lattice,
    spacing: f64,
    limits: &Limits,
    total: &mut f64,
    budget_ok: &mut bool,
) -> Option<Vec<usize>> {
    let pointer = format!("{p}/spacing");
    let extents: Vec<f64> = l.min.iter().zip(&l.max).map(|(lo, hi)| hi - lo).collect();
    let ratios: Vec<f64> = extents.iter().map(|e| e / spacing).collect();
    let count: f64 = ratios.iter().map(|r| r.round().max(1.0)).product();
    if count > limits.max_particles as f64 {
        let count = if count.is_finite() {
            short(count)
        } else {
            "more than 1e308".to_string()
        };
        c.push(
            pointer,
            format!(
                "would create {count} particles, more than the limit {}",
                limits.max_particles
            ),
        );
        *budget_ok = false;
        return None;
    }
    *total += count;
    let mut ok = true;
    let mut counts = Vec::with_capacity(extents.len());
    for (axis, (&extent, &ratio)) in extents.iter().zip(&ratios).enumerate() {
        let n = ratio.round();
        if n < 1.0 {
            c.push(
                &pointer,
                format!(
                    "box extent {} along axis {axis} is less than one spacing ({spacing})",
                    short(extent)
                ),
            );
            ok = false;
        } else if (n * spacing - extent).abs() > LATTICE_RTOL * extent + LATTICE_ATOL {
            c.push(
                &pointer,
                format!(
                    "box extent {} along axis {axis} is not a whole number of spacings ({})",
                    short(extent),
                    short(ratio)
                ),
            );
            ok = false;
        }
        // n ≤ max_particles here, so the conversion is exact.
        counts.push(n as usize);
    }
    ok.then_some(counts)
}

/// The box lies inside the domain, up to `1e-9` of the domain's extent.
fn inside(c: &mut Checker, p: &str, l: &Lattice, domain: &Domain) {
    for axis in 0..l.min.len() {
        let (lo, hi) = (domain.min[axis], domain.max[axis]);
        let tol = GEOMETRY_RTOL * (hi - lo);
        if l.min[axis] < lo - tol || l.max[axis] > hi + tol {
            c.push(
                format!("{p}/box"),
                format!(
                    "box [{}, {}] along axis {axis} is outside the domain [{lo}, {hi}]",
                    l.min[axis], l.max[axis]
                ),
            );
        }
    }
}

/// The box shares no positive volume with an earlier block's box.
fn overlaps(c: &mut Checker, p: &str, l: &Lattice, earlier: &[Option<Lattice>], domain: &Domain) {
    for (j, other) in earlier.iter().enumerate() {
        let Some(other) = other else { continue };
        let overlap = (0..l.min.len()).all(|axis| {
            let tol = GEOMETRY_RTOL * (domain.max[axis] - domain.min[axis]);
            let lo = l.min[axis].max(other.min[axis]);
            let hi = l.max[axis].min(other.max[axis]);
            hi - lo > tol
        });
        if overlap {
            c.push(
                format!("{p}/box"),
                format!("box overlaps the box of block {j} (/particles/{j}/box)"),
            );
        }
    }
}
