//! Validation: [`CaseSpec`] → [`Case`], reporting every problem at once.
//!
//! Each rule names the offending value and points at it with an RFC 6901 pointer from the
//! document root. Checks go on after a failure wherever the value they need is still known,
//! so one pass lists everything to fix.

mod check;
mod particles;
mod reference;

use check::Checker;

use crate::case::{
    Boundary, Case, Conductivity, DensityMethod, Domain, Eos, Integrator, Kernel, Limits, Output,
    Physics, Sph, Time, Viscosity,
};
use crate::case_spec::{
    BoundarySpec, CaseSpec, ConductivitySpec, DensitySpec, EosSpec, IntegratorSpec, KernelSpec,
    OutputSpec, PhysicsSpec, SmoothingSpec, SphSpec, TimeSpec, ViscositySpec,
};
use crate::error::ValidationErrors;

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
    let blocks = particles::blocks(&mut c, &spec.particles, dimension, domain.as_ref(), limits);
    let physics = physics(&mut c, &spec.physics, dimension);
    let sph = sph(&mut c, &spec.sph);
    let time = time(&mut c, &spec.time, limits);
    let output = output(&mut c, &spec.output, time.as_ref());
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
        ) if c.errors.is_empty() => Ok(Case {
            name,
            dimension,
            domain,
            blocks,
            physics,
            sph,
            time,
            output,
            reference,
        }),
        _ => Err(ValidationErrors(c.errors)),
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

fn domain(c: &mut Checker, spec: &CaseSpec, dimension: Option<usize>) -> Option<Domain> {
    let d = &spec.domain;
    let min = c.vector("/domain/min", &d.min, dimension);
    let max = c.vector("/domain/max", &d.max, dimension);
    let boundaries = c
        .length("/domain/boundaries", d.boundaries.len(), dimension)
        .then(|| {
            d.boundaries
                .iter()
                .map(|b| match b {
                    BoundarySpec::Periodic => Boundary::Periodic,
                    BoundarySpec::Wall => Boundary::Wall,
                })
                .collect()
        });
    let (min, max) = (min?, max?);
    let non_empty = c.non_empty("/domain", "domain", &min, &max);
    let boundaries = boundaries?;
    non_empty.then_some(Domain {
        min,
        max,
        boundaries,
    })
}

fn physics(c: &mut Checker, spec: &PhysicsSpec, dimension: Option<usize>) -> Option<Physics> {
    let eos = match spec.eos {
        EosSpec::IdealGas { gamma } => c
            .greater("/physics/eos/ideal_gas/gamma", gamma, 1.0)
            .map(|gamma| Eos::IdealGas { gamma }),
    };
    let v = "/physics/viscosity";
    let viscosity = match spec.viscosity {
        ViscositySpec::None => Some(Viscosity::None),
        ViscositySpec::Monaghan1992 {
            alpha,
            beta,
            epsilon,
        } => {
            let alpha = c.non_negative(&format!("{v}/monaghan1992/alpha"), alpha);
            let beta = c.non_negative(&format!("{v}/monaghan1992/beta"), beta);
            let epsilon = c.positive(&format!("{v}/monaghan1992/epsilon"), epsilon);
            Some(Viscosity::Monaghan1992 {
                alpha: alpha?,
                beta: beta?,
                epsilon: epsilon?,
            })
        }
        ViscositySpec::Cleary1998 { alpha, epsilon } => {
            let alpha = c.non_negative(&format!("{v}/cleary1998/alpha"), alpha);
            let epsilon = c.positive(&format!("{v}/cleary1998/epsilon"), epsilon);
            Some(Viscosity::Cleary1998 {
                alpha: alpha?,
                epsilon: epsilon?,
            })
        }
        ViscositySpec::Monaghan1997 { alpha, beta } => {
            let alpha = c.non_negative(&format!("{v}/monaghan1997/alpha"), alpha);
            let beta = c.non_negative(&format!("{v}/monaghan1997/beta"), beta);
            Some(Viscosity::Monaghan1997 {
                alpha: alpha?,
                beta: beta?,
            })
        }
    };
    let conductivity = match spec.conductivity {
        ConductivitySpec::None => Some(Conductivity::None),
        ConductivitySpec::Price2008 { alpha_u } => c
            .non_negative("/physics/conductivity/price2008/alpha_u", alpha_u)
            .map(|alpha_u| Conductivity::Price2008 { alpha_u }),
    };
    let gravity = match &spec.gravity {
        Some(g) => c.vector("/physics/gravity", g, dimension).map(Some),
        None => Some(None),
    };
    Some(Physics {
        eos: eos?,
        viscosity: viscosity?,
        conductivity: conductivity?,
        gravity: gravity?,
    })
}

fn sph(c: &mut Checker, spec: &SphSpec) -> Option<Sph> {
    let kernel = match spec.kernel {
        KernelSpec::CubicSpline => Kernel::CubicSpline,
        KernelSpec::QuinticSpline => Kernel::QuinticSpline,
        KernelSpec::WendlandC2 => Kernel::WendlandC2,
        KernelSpec::WendlandC4 => Kernel::WendlandC4,
    };
    let eta = match spec.eta {
        Some(eta) => c.within("/sph/eta", eta, (0.5, 4.0), true),
        None => Some(kernel.default_eta()),
    };
    let h_tolerance = c.within("/sph/h_tolerance", spec.h_tolerance, (0.0, 0.1), false);
    Some(Sph {
        kernel,
        eta: eta?,
        adaptive_h: spec.smoothing_length == SmoothingSpec::Adaptive,
        h_tolerance: h_tolerance?,
        density: match spec.density {
            DensitySpec::Summation => DensityMethod::Summation,
            DensitySpec::Continuity => DensityMethod::Continuity,
        },
        shepard: spec.shepard,
        integrator: match spec.integrator {
            IntegratorSpec::VerletDkd => Integrator::VerletDkd,
            IntegratorSpec::LeapfrogKdk => Integrator::LeapfrogKdk,
        },
    })
}

fn time(c: &mut Checker, spec: &TimeSpec, limits: &Limits) -> Option<Time> {
    let end = c.positive("/time/end", spec.end);
    let cfl = c.within("/time/cfl", spec.cfl, (0.0, 1.0), false);
    let acceleration_factor = c.within(
        "/time/acceleration_factor",
        spec.acceleration_factor,
        (0.0, 1.0),
        false,
    );
    let fixed_dt = match spec.dt {
        None => Some(None),
        Some(dt) => match (c.positive("/time/dt", dt), end) {
            (Some(dt), Some(end)) if dt > end => {
                c.push("/time/dt", format!("must be ≤ end ({end}), got {dt}"));
                None
            }
            (dt, _) => dt.map(Some),
        },
    };
    let dt_min = match (spec.dt_min, end) {
        (None, end) => end.map(|end| end * 1e-10),
        (Some(dt_min), end) => match (c.positive("/time/dt_min", dt_min), end) {
            (Some(dt_min), Some(end)) if dt_min >= end => {
                c.push(
                    "/time/dt_min",
                    format!("must be < end ({end}), got {dt_min}"),
                );
                None
            }
            (dt_min, _) => dt_min,
        },
    };
    let max_steps = match spec.max_steps {
        0 => {
            c.push("/time/max_steps", "must be ≥ 1, got 0");
            None
        }
        n if n > limits.max_steps => {
            c.push(
                "/time/max_steps",
                format!("must be ≤ {} (the limit), got {n}", limits.max_steps),
            );
            None
        }
        n => Some(n),
    };
    Some(Time {
        end: end?,
        cfl: cfl?,
        acceleration_factor: acceleration_factor?,
        fixed_dt: fixed_dt?,
        dt_min: dt_min?,
        max_steps: max_steps?,
    })
}

fn output(c: &mut Checker, spec: &OutputSpec, time: Option<&Time>) -> Option<Output> {
    let frame_interval = match spec.frame_interval {
        Some(f) => c.positive("/output/frame_interval", f)?,
        None => time?.end / 20.0,
    };
    Some(Output { frame_interval })
}
