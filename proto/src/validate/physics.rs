//! Validation of the physical model: the equation of state, the artificial viscosity and
//! conductivity with their switches, the physical viscosity, gravity and the flow-speed hint.

use super::check::{passed, Checker};
use crate::case::Physics;
use crate::case_spec::{
    ConductivitySpec, ConductivitySwitchSpec, EosSpec, PhysicalViscositySpec, PhysicsSpec,
    ViscositySpec, ViscositySwitchSpec,
};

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
            let c0 = c0.is_none_or(|c0| c.positive(&format!("{t}/c0"), c0).is_some());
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

pub(super) fn physics(
    c: &mut Checker,
    spec: &PhysicsSpec,
    dimension: Option<usize>,
) -> Option<Physics> {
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
