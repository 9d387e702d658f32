//! Validation of the SPH numerics: η, the h tolerance, the continuity density's options
//! (δ-SPH, Shepard re-initialisation), XSPH, shifting and EDAC, and what each needs of the
//! equation of state.

use super::check::Checker;
use crate::case::Sph;
use crate::case_spec::{
    DensitySpec, EosSpec, PrecisionSpec, PressureSpec, ShiftingSpec, SmoothingSpec, SphSpec,
};

pub(super) fn sph(c: &mut Checker, spec: &SphSpec, eos: &EosSpec) -> Option<Sph> {
    let eta = match spec.eta {
        Some(eta) => c.within("/sph/eta", eta, (0.5, 4.0), true),
        None => Some(spec.kernel.default_eta()),
    };
    let h_tolerance = c.within("/sph/h_tolerance", spec.h_tolerance, (0.0, 0.1), false);
    let continuity = spec.density == DensitySpec::Continuity;
    let tait = matches!(eos, EosSpec::Tait { .. });
    let delta_sph = match spec.delta_sph {
        None => Some(None),
        Some(delta) => {
            let delta = c.within("/sph/delta_sph", delta, (0.0, 1.0), true);
            continuity_only(c, "/sph/delta_sph", "δ-SPH diffuses", continuity);
            if !tait {
                c.push(
                    "/sph/delta_sph",
                    "δ-SPH diffuses the density with the sound speed c0 of a liquid: it needs \
                     the tait equation of state",
                );
            }
            delta.filter(|_| continuity && tait).map(Some)
        }
    };
    let shepard_every = match spec.shepard_every {
        None => Some(None),
        Some(0) => {
            c.push("/sph/shepard_every", "must be ≥ 1, got 0");
            None
        }
        Some(k) => {
            continuity_only(c, "/sph/shepard_every", "it re-initialises", continuity);
            continuity.then_some(Some(k))
        }
    };
    let xsph = match spec.xsph {
        None => Some(None),
        Some(eps) => c.within("/sph/xsph", eps, (0.0, 1.0), true).map(Some),
    };
    let shifting = shifting(c, spec.shifting, eos);
    let pressure = match spec.pressure {
        PressureSpec::EquationOfState => Some(spec.pressure),
        PressureSpec::Edac { alpha } => {
            let alpha = c.within("/sph/pressure/edac/alpha", alpha, (0.0, 10.0), false);
            if !tait {
                c.push(
                    "/sph/pressure",
                    "edac evolves a liquid's pressure: it needs the tait equation of state",
                );
            }
            alpha.filter(|_| tait).map(|_| spec.pressure)
        }
    };
    let precision = precision(c, spec);
    Some(Sph {
        kernel: spec.kernel,
        eta: eta?,
        smoothing_length: spec.smoothing_length,
        h_tolerance: h_tolerance?,
        density: spec.density,
        shepard: spec.shepard,
        integrator: spec.integrator,
        delta_sph: delta_sph?,
        shepard_every: shepard_every?,
        xsph: xsph?,
        shifting: shifting?,
        pressure: pressure?,
        precision: precision?,
    })
}

/// "mixed" is the plain pair loop's: refused, with the option that stands in its way, for a
/// case whose numerics take another loop. The physics' rarer terms and the one h are checked
/// by the engine when it sets the case up.
fn precision(c: &mut Checker, spec: &SphSpec) -> Option<PrecisionSpec> {
    if spec.precision == PrecisionSpec::F64 {
        return Some(spec.precision);
    }
    let blockers = [
        (
            spec.smoothing_length == SmoothingSpec::Adaptive,
            "smoothing_length \"adaptive\" (give \"fixed\")",
        ),
        (
            matches!(spec.pressure, PressureSpec::Edac { .. }),
            "pressure \"edac\"",
        ),
        (spec.xsph.is_some(), "xsph"),
        (spec.shifting != ShiftingSpec::None, "shifting"),
    ];
    let mut ok = true;
    for (_, what) in blockers.iter().filter(|(on, _)| *on) {
        c.push(
            "/sph/precision",
            format!(
                "\"mixed\" computes only the plain pair loop in f32, which {what} does not take"
            ),
        );
        ok = false;
    }
    ok.then_some(spec.precision)
}

/// The transport velocity takes its background pressure from the tait equation of state.
fn shifting(c: &mut Checker, spec: ShiftingSpec, eos: &EosSpec) -> Option<ShiftingSpec> {
    if spec == ShiftingSpec::None {
        return Some(spec);
    }
    match *eos {
        EosSpec::Tait {
            background_pressure,
            ..
        } if background_pressure > 0.0 => Some(spec),
        EosSpec::Tait {
            background_pressure,
            ..
        } => {
            c.push(
                "/sph/shifting",
                format!(
                    "transport_velocity needs background_pressure > 0 in the tait equation of \
                     state (/physics/eos/tait/background_pressure), got {background_pressure}"
                ),
            );
            None
        }
        EosSpec::IdealGas { .. } => {
            c.push(
                "/sph/shifting",
                "transport_velocity needs the tait equation of state with \
                 background_pressure > 0",
            );
            None
        }
    }
}

/// An option of the continuity density, given with the summation density.
fn continuity_only(c: &mut Checker, pointer: &str, what: &str, continuity: bool) {
    if !continuity {
        c.push(
            pointer,
            format!(
                "only used with density \"continuity\" ({what} the integrated density), \
                 got \"summation\""
            ),
        );
    }
}
