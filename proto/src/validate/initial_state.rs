//! Validation of the per-block initial-state fields beyond a uniform state: an energy
//! injection (a point explosion) and a radial velocity (an implosion).

use super::check::Checker;
use crate::case_spec::{
    BlockKindSpec, BlockSpec, EnergyInjectionSpec, EosSpec, RadialVelocitySpec,
};

/// A fluid block of an ideal gas with an `internal_energy`; a centre inside the box, radius
/// and energy > 0, and a lattice point within the radius. `Some(None)` when there is none.
pub(crate) fn energy_injection(
    c: &mut Checker,
    p: &str,
    spec: &BlockSpec,
    eos: &EosSpec,
    dimension: Option<usize>,
    lattice: Option<(&[f64], f64, &[usize])>,
) -> Option<Option<EnergyInjectionSpec>> {
    let Some(inj) = &spec.energy_injection else {
        return Some(None);
    };
    let p = format!("{p}/energy_injection");
    let mut ok = true;
    if spec.kind == BlockKindSpec::Wall {
        c.push(
            &p,
            "only fluid blocks take an energy injection, this is a wall block",
        );
        ok = false;
    }
    if !matches!(eos, EosSpec::IdealGas { .. }) {
        c.push(
            &p,
            "needs the ideal_gas equation of state: the energy goes into the internal energy",
        );
        ok = false;
    }
    if spec.internal_energy.is_none() {
        c.push(
            &p,
            "needs the block's internal_energy (not pressure): the injected energy is added to it",
        );
        ok = false;
    }
    let centre = c.vector(&format!("{p}/centre"), &inj.centre, dimension);
    let radius = c.positive(&format!("{p}/radius"), inj.radius);
    let energy = c.positive(&format!("{p}/energy"), inj.energy);
    let (centre, radius, energy) = (centre?, radius?, energy?);
    if let Some((min, spacing, counts)) = lattice {
        // The lattice is separable: the nearest lattice point is the nearest on every axis.
        let mut d2 = 0.0;
        let mut inside = true;
        for (k, &x) in centre.iter().enumerate() {
            let hi = min[k] + counts[k] as f64 * spacing;
            inside &= min[k] <= x && x <= hi;
            let i = ((x - min[k]) / spacing - 0.5)
                .round()
                .clamp(0.0, counts[k] as f64 - 1.0);
            d2 += (min[k] + (i + 0.5) * spacing - x).powi(2);
        }
        if !inside {
            c.push(format!("{p}/centre"), "must lie inside the block's box");
            ok = false;
        } else if d2.sqrt() > radius {
            c.push(
                format!("{p}/radius"),
                format!(
                    "no particle of the block lies within {radius} of the centre (the nearest \
                     is {:.3e} away): raise the radius",
                    d2.sqrt()
                ),
            );
            ok = false;
        }
    }
    ok.then_some(Some(EnergyInjectionSpec {
        centre,
        radius,
        energy,
    }))
}

/// A fluid block without a uniform `velocity`; a centre of `dimension` entries and a finite
/// speed. `Some(None)` when there is none.
pub(crate) fn radial_velocity(
    c: &mut Checker,
    p: &str,
    spec: &BlockSpec,
    dimension: Option<usize>,
) -> Option<Option<RadialVelocitySpec>> {
    let Some(rv) = &spec.radial_velocity else {
        return Some(None);
    };
    let p = format!("{p}/radial_velocity");
    let mut ok = true;
    if spec.kind == BlockKindSpec::Wall {
        c.push(
            &p,
            "only fluid blocks take a radial velocity, this is a wall block",
        );
        ok = false;
    }
    if spec.velocity.is_some() {
        c.push(&p, "give either velocity or radial_velocity, got both");
        ok = false;
    }
    if spec.velocity_field.is_some() {
        c.push(
            &p,
            "give either velocity_field or radial_velocity, got both",
        );
        ok = false;
    }
    let centre = c.vector(&format!("{p}/centre"), &rv.centre, dimension);
    let speed = c.finite(&format!("{p}/speed"), rv.speed);
    let (centre, speed) = (centre?, speed?);
    ok.then_some(Some(RadialVelocitySpec { centre, speed }))
}
