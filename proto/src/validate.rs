//! Validation: [`CaseSpec`] → [`Case`], reporting every problem at once.
//!
//! Each rule names the offending value and points at it with an RFC 6901 pointer from the
//! document root. Checks go on after a failure wherever the value they need is still known,
//! so one pass lists everything to fix.

mod check;
mod initial_state;
mod particles;
mod reference;
mod scales;

use check::{passed, Checker};

use crate::case::{Case, Limits, Output, Physics, Sph};
use crate::case_spec::{
    CaseSpec, ConductivitySpec, ConductivitySwitchSpec, DensitySpec, DomainSpec, EosSpec,
    OutputSpec, PhysicalViscositySpec, PhysicsSpec, PressureSpec, ShiftingSpec, SphSpec, TimeSpec,
    ViscositySpec, ViscositySwitchSpec,
};
use crate::error::ValidationErrors;
use crate::numbers::short;

/// Longest accepted case name, in characters.
const MAX_NAME_LEN: usize = 128;

/// Validates `spec` against `limits`, returning every problem found when it is not valid.
pub fn validate_case(spec: &CaseSpec, limits: &Limits) -> Result<Case, ValidationErrors> {
    let mut c = Checker::default();
    let name = name(&mut c, &spec.name);
    let dimension = match spec.dimension {
        d @ 1..=3 => Some(usize::from(d)),
        d => {
            c.push("/dimension", format!("must be 1, 2 or 3, got {d}"));
            None
        }
    };
    let domain = domain(&mut c, spec, dimension);
    let blocks = particles::blocks(
        &mut c,
        &spec.particles,
        &spec.physics,
        dimension,
        domain.as_ref(),
        limits,
    );
    let physics = physics(&mut c, &spec.physics, dimension);
    let sph = sph(&mut c, &spec.sph, &spec.physics.eos);
    let time = time(&mut c, &spec.time, limits);
    let output = output(&mut c, &spec.output, time.as_ref(), limits);
    let reference = match &spec.reference {
        Some(r) => reference::reference(&mut c, r, dimension, domain.as_ref()).map(Some),
        None => Some(None),
    };
    match (
        name, dimension, domain, blocks, physics, sph, time, output, reference,
    ) {
        (
            Some(name),
            Some(dimension),
            Some(domain),
            Some(blocks),
            Some(physics),
            Some(sph),
            Some(time),
            Some(output),
            Some(reference),
        ) if c.errors.is_empty() => {
            let case = Case {
                name,
                dimension,
                domain,
                blocks,
                physics,
                sph,
                time,
                output,
                reference,
            };
            derived_sound_speed(&mut c, &case);
            scales::derived_scales(&mut c, &case);
            reference::kelvin_helmholtz_needs(&mut c, &case);
            if c.errors.is_empty() {
                Ok(case)
            } else {
                Err(ValidationErrors(c.errors))
            }
        }
        _ => Err(ValidationErrors(c.errors)),
    }
}

/// A tait case without `c0` needs something to derive it from.
fn derived_sound_speed(c: &mut Checker, case: &Case) {
    // A gravity whose magnitude overflows is named by the derived scales' check instead.
    let g = case.physics.gravity.as_deref().unwrap_or(&[]);
    if !g.iter().map(|x| x * x).sum::<f64>().is_finite() {
        return;
    }
    if let EosSpec::Tait { c0: None, .. } = case.physics.eos {
        if case.expected_max_speed() <= 0.0 {
            c.push(
                "/physics/eos/tait",
                "give c0 (or physics.expected_max_speed): without gravity or a block velocity \
                 the expected maximum speed is 0, so c0 cannot be derived from it",
            );
        }
    }
}

impl TryFrom<CaseSpec> for Case {
    type Error = ValidationErrors;

    /// Validates against [`Limits::default`]; use [`validate_case`] for other limits.
    fn try_from(spec: CaseSpec) -> Result<Self, Self::Error> {
        validate_case(&spec, &Limits::default())
    }
}

fn name(c: &mut Checker, name: &str) -> Option<String> {
    let len = name.chars().count();
    if len == 0 {
        c.push("/name", "must not be empty");
        return None;
    }
    if len > MAX_NAME_LEN {
        c.push(
            "/name",
            format!("must have at most {MAX_NAME_LEN} characters, got {len}"),
        );
        return None;
    }
    let allowed = |ch: char| ch.is_ascii_alphanumeric() || matches!(ch, '_' | '.' | '-');
    if let Some(bad) = name.chars().find(|&ch| !allowed(ch)) {
        c.push(
            "/name",
            format!("must contain only A-Z a-z 0-9 _ . -, got {name:?} (character {bad:?})"),
        );
        return None;
    }
    Some(name.to_string())
}

fn domain(c: &mut Checker, spec: &CaseSpec, dimension: Option<usize>) -> Option<DomainSpec> {
    let d = &spec.domain;
    let min = c.vector("/domain/min", &d.min, dimension);
    let max = c.vector("/domain/max", &d.max, dimension);
    let boundaries = c.length("/domain/boundaries", d.boundaries.len(), dimension);
    let (min, max) = (min?, max?);
    let non_empty = c.non_empty("/domain", "domain", &min, &max);
    (boundaries && non_empty).then(|| d.clone())
}

fn eos(c: &mut Checker, spec: &EosSpec) -> Option<EosSpec> {
    let ok = match *spec {
        EosSpec::IdealGas { gamma } => c
            .greater("/physics/eos/ideal_gas/gamma", gamma, 1.0)
            .is_some(),
        EosSpec::Tait {
            rho0,
            c0,
            gamma,
            background_pressure,
        } => {
            let t = "/physics/eos/tait";
            let rho0 = c.positive(&format!("{t}/rho0"), rho0);
            // Without c0 there is nothing to check here: it is derived (`Case::sound_speed`).
            let c0 = c0.map_or(true, |c0| c.positive(&format!("{t}/c0"), c0).is_some());
            let gamma = c.greater(&format!("{t}/gamma"), gamma, 1.0);
            let background_pressure =
                c.non_negative(&format!("{t}/background_pressure"), background_pressure);
            c0 && passed(&[rho0, gamma, background_pressure])
        }
    };
    ok.then_some(*spec)
}

fn viscosity(c: &mut Checker, spec: &ViscositySpec) -> Option<ViscositySpec> {
    let v = "/physics/viscosity";
    let checks = match *spec {
        ViscositySpec::None => vec![],
        ViscositySpec::Monaghan1992 {
            alpha,
            beta,
            epsilon,
        } => vec![
            c.non_negative(&format!("{v}/monaghan1992/alpha"), alpha),
            c.non_negative(&format!("{v}/monaghan1992/beta"), beta),
            c.positive(&format!("{v}/monaghan1992/epsilon"), epsilon),
        ],
        ViscositySpec::Cleary1998 { alpha, epsilon } => vec![
            c.non_negative(&format!("{v}/cleary1998/alpha"), alpha),
            c.positive(&format!("{v}/cleary1998/epsilon"), epsilon),
        ],
        ViscositySpec::Monaghan1997 { alpha, beta } => vec![
            c.non_negative(&format!("{v}/monaghan1997/alpha"), alpha),
            c.non_negative(&format!("{v}/monaghan1997/beta"), beta),
        ],
    };
    passed(&checks).then_some(*spec)
}

fn viscosity_switch(
    c: &mut Checker,
    spec: &ViscositySwitchSpec,
    viscosity: &ViscositySpec,
) -> Option<ViscositySwitchSpec> {
    let ViscositySwitchSpec::MorrisMonaghan1997 { alpha_min, decay } = *spec else {
        return Some(ViscositySwitchSpec::None);
    };
    let s = "/physics/viscosity_switch/morris_monaghan1997";
    let ceiling = match *viscosity {
        ViscositySpec::Monaghan1992 { alpha, .. } | ViscositySpec::Monaghan1997 { alpha, .. } => {
            alpha
        }
        ViscositySpec::None | ViscositySpec::Cleary1998 { .. } => {
            c.push(
                "/physics/viscosity_switch",
                "a switch sets the coefficient alpha of the viscosity per particle: it needs \
                 monaghan1992 or monaghan1997",
            );
            return None;
        }
    };
    let decay = c.positive(&format!("{s}/decay"), decay);
    let alpha_min = c
        .non_negative(&format!("{s}/alpha_min"), alpha_min)
        .filter(|&a| {
            let fits = a <= ceiling;
            if !fits {
                c.push(
                    format!("{s}/alpha_min"),
                    format!(
                        "must not exceed the viscosity's alpha ({ceiling}), the switch's ceiling"
                    ),
                );
            }
            fits
        });
    passed(&[alpha_min, decay]).then_some(*spec)
}

fn conductivity_switch(
    c: &mut Checker,
    spec: &ConductivitySwitchSpec,
    conductivity: Option<ConductivitySpec>,
) -> Option<ConductivitySwitchSpec> {
    let ConductivitySwitchSpec::Price2008 { alpha_u_min, decay } = *spec else {
        return Some(ConductivitySwitchSpec::None);
    };
    let s = "/physics/conductivity_switch/price2008";
    let ceiling = match conductivity? {
        ConductivitySpec::Price2008 { alpha_u } => alpha_u,
        ConductivitySpec::None => {
            c.push(
                "/physics/conductivity_switch",
                "a switch sets the coefficient alpha_u of the conductivity per particle: it \
                 needs a conductivity",
            );
            return None;
        }
    };
    let decay = c.positive(&format!("{s}/decay"), decay);
    let alpha_u_min = c
        .non_negative(&format!("{s}/alpha_u_min"), alpha_u_min)
        .filter(|&a| {
            let fits = a <= ceiling;
            if !fits {
                c.push(
                    format!("{s}/alpha_u_min"),
                    format!(
                        "must not exceed the conductivity's alpha_u ({ceiling}), the switch's \
                         ceiling"
                    ),
                );
            }
            fits
        });
    passed(&[alpha_u_min, decay]).then_some(*spec)
}

fn physics(c: &mut Checker, spec: &PhysicsSpec, dimension: Option<usize>) -> Option<Physics> {
    // Each part in its own function, so that a `?` there never skips the checks after it.
    let eos = eos(c, &spec.eos);
    let viscosity = viscosity(c, &spec.viscosity);
    let viscosity_switch = viscosity_switch(c, &spec.viscosity_switch, &spec.viscosity);
    let conductivity = conductivity(c, spec);
    let conductivity_switch = conductivity_switch(c, &spec.conductivity_switch, conductivity);
    let physical_viscosity = match spec.physical_viscosity {
        PhysicalViscositySpec::None => true,
        PhysicalViscositySpec::Morris1997 { nu } => c
            .positive("/physics/physical_viscosity/morris1997/nu", nu)
            .is_some(),
    };
    let gravity = match &spec.gravity {
        Some(g) => c.vector("/physics/gravity", g, dimension).map(Some),
        None => Some(None),
    };
    let expected_max_speed = match spec.expected_max_speed {
        Some(v) => c.positive("/physics/expected_max_speed", v).map(Some),
        None => Some(None),
    };
    Some(Physics {
        eos: eos?,
        viscosity: viscosity?,
        viscosity_switch: viscosity_switch?,
        conductivity: conductivity?,
        conductivity_switch: conductivity_switch?,
        physical_viscosity: physical_viscosity.then_some(spec.physical_viscosity)?,
        gravity: gravity?,
        wall: spec.wall,
        expected_max_speed: expected_max_speed?,
    })
}

/// The conductivity, resolved: Price (2008) with α_u = 1 for a gas that gives none; none for a
/// liquid, which has no energy equation.
fn conductivity(c: &mut Checker, spec: &PhysicsSpec) -> Option<ConductivitySpec> {
    let tait = matches!(spec.eos, EosSpec::Tait { .. });
    match (&spec.conductivity, tait) {
        (None, true) | (Some(ConductivitySpec::None), _) => Some(ConductivitySpec::None),
        (None, false) => Some(ConductivitySpec::Price2008 { alpha_u: 1.0 }),
        (Some(ConductivitySpec::Price2008 { .. }), true) => {
            c.push(
                "/physics/conductivity",
                "not used with the tait equation of state: there is no energy equation; \
                 give \"none\" or leave it out",
            );
            None
        }
        (Some(given @ ConductivitySpec::Price2008 { alpha_u }), false) => c
            .non_negative("/physics/conductivity/price2008/alpha_u", *alpha_u)
            .map(|_| *given),
    }
}

fn sph(c: &mut Checker, spec: &SphSpec, eos: &EosSpec) -> Option<Sph> {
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
    })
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

fn time(c: &mut Checker, spec: &TimeSpec, limits: &Limits) -> Option<TimeSpec> {
    let end = c.positive("/time/end", spec.end);
    let cfl = c.within("/time/cfl", spec.cfl, (0.0, 1.0), false);
    let acceleration_factor = c.within(
        "/time/acceleration_factor",
        spec.acceleration_factor,
        (0.0, 1.0),
        false,
    );
    let dt = match spec.dt {
        None => true,
        Some(dt) => match (c.positive("/time/dt", dt), end) {
            (Some(dt), Some(end)) if dt > end => {
                c.push("/time/dt", format!("must be ≤ end ({end}), got {dt}"));
                false
            }
            (dt, _) => dt.is_some(),
        },
    };
    let dt_min = match spec.dt_min {
        // The default, end·1e-10, is below any valid end.
        None => true,
        Some(dt_min) => match (c.positive("/time/dt_min", dt_min), end) {
            (Some(dt_min), Some(end)) if dt_min >= end => {
                c.push(
                    "/time/dt_min",
                    format!("must be < end ({end}), got {dt_min}"),
                );
                false
            }
            (dt_min, _) => dt_min.is_some(),
        },
    };
    let max_steps = match spec.max_steps {
        0 => {
            c.push("/time/max_steps", "must be ≥ 1, got 0");
            false
        }
        n if n > limits.max_steps => {
            c.push(
                "/time/max_steps",
                format!("must be ≤ {} (the limit), got {n}", limits.max_steps),
            );
            false
        }
        _ => true,
    };
    (passed(&[end, cfl, acceleration_factor]) && dt && dt_min && max_steps).then(|| spec.clone())
}

fn output(
    c: &mut Checker,
    spec: &OutputSpec,
    time: Option<&TimeSpec>,
    limits: &Limits,
) -> Option<Output> {
    let pointer = "/output/frame_interval";
    let frame_interval = match spec.frame_interval {
        Some(f) => c.positive(pointer, f)?,
        None => time?.end / 20.0,
    };
    if let Some(end) = time.map(|t| t.end) {
        // A frame every interval, and the frames at t = 0 and at the end.
        let frames = (end / frame_interval).ceil() + 1.0;
        if frames.is_nan() || frames > limits.max_frames as f64 {
            let count = if frames.is_finite() {
                short(frames)
            } else {
                "more than 1e308".to_string()
            };
            c.push(
                pointer,
                format!(
                    "asks for {count} frames (time.end {} / frame_interval {}, and the frame at \
                     t = 0), more than the limit {}: give a frame_interval of at least {}",
                    short(end),
                    short(frame_interval),
                    limits.max_frames,
                    short(end / (limits.max_frames.max(2) - 1) as f64)
                ),
            );
            return None;
        }
    }
    Some(Output { frame_interval })
}
