//! The quantities the engine derives from a case's inputs, each an ordinary float: a particle's
//! volume and mass, its smoothing length and the kernel's scale `1/h^(d+1)`, an ideal gas's
//! specific internal energy, sound speed and `P/ρ²`, a liquid's sound speed c0 and stiffness
//! `B = ρ0 c0²/γ`, the magnitude of gravity. Every input can be finite and in range while one of these underflows to 0 (a
//! density of 5e-324 gives a mass of 0, then an h of 0 and NaN densities) or overflows to ∞; such
//! a case is refused here, at the pointer of the input that causes it, naming the quantity.

use super::check::Checker;
use crate::case::{Case, Thermo};
use crate::case_spec::EosSpec;
use crate::numbers::short;

/// Smallest positive normal `f64`: below it a quantity has lost its precision (subnormal) or is 0.
const NORMAL_MIN: f64 = f64::MIN_POSITIVE;

/// `None` when `value` is a positive normal float, else why not ("underflows to …").
fn abnormal(value: f64) -> Option<String> {
    if value.is_nan() {
        Some("is not a number".into())
    } else if value.is_infinite() {
        Some("overflows".into())
    } else if value < NORMAL_MIN {
        Some(format!(
            "underflows ({} is below the smallest normal float, 2.2e-308)",
            short(value)
        ))
    } else {
        None
    }
}

/// Records at `pointer` that `quantity` (= `value`) is out of the float range, if it is.
fn range(c: &mut Checker, pointer: &str, quantity: &str, value: f64) -> bool {
    match abnormal(value) {
        Some(why) => {
            c.push(pointer, format!("the derived {quantity} {why}"));
            false
        }
        None => true,
    }
}

/// Checks the derived scales of an otherwise valid case.
pub(crate) fn derived_scales(c: &mut Checker, case: &Case) {
    let d = case.dimension as i32;
    for (i, b) in case.blocks.iter().enumerate() {
        let p = format!("/particles/{i}");
        let spacing = format!("{p}/spacing");
        let volume = b.spacing.powi(d);
        if !range(c, &spacing, "particle volume spacing^d", volume) {
            continue;
        }
        let h = case.sph.eta * b.spacing;
        let gradient = h.powi(-(d + 1));
        if !range(c, &spacing, "smoothing length h = eta·spacing", h)
            || !range(c, &spacing, "kernel gradient scale 1/h^(d+1)", gradient)
        {
            continue;
        }
        let mass = b.density * volume;
        if !range(
            c,
            &format!("{p}/density"),
            "particle mass density·spacing^d",
            mass,
        ) {
            continue;
        }
        if let EosSpec::IdealGas { gamma } = case.physics.eos {
            let (pointer, u) = match b.initial {
                Thermo::Pressure(pressure) => (
                    format!("{p}/pressure"),
                    pressure / ((gamma - 1.0) * b.density),
                ),
                Thermo::InternalEnergy(u) => (format!("{p}/internal_energy"), u),
                Thermo::FromDensity => continue,
            };
            let pressure = (gamma - 1.0) * b.density * u;
            let sound_speed = (gamma * (gamma - 1.0) * u).sqrt();
            let _ = range(c, &pointer, "specific internal energy u = P/((γ−1)ρ)", u)
                && range(c, &pointer, "pressure P = (γ−1)ρu", pressure)
                && range(c, &pointer, "sound speed √(γ(γ−1)u)", sound_speed)
                && range(
                    c,
                    &pointer,
                    "pressure term P/ρ²",
                    pressure / (b.density * b.density),
                );
        }
    }
    if let Some(g) = case.physics.gravity.as_deref() {
        let magnitude = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !magnitude.is_finite() {
            c.push(
                "/physics/gravity",
                "the derived magnitude |g| overflows (its square is beyond the float range)",
            );
            return;
        }
    }
    if let EosSpec::Tait {
        rho0, gamma, c0, ..
    } = case.physics.eos
    {
        // Without c0 it is derived (10 × the expected maximum speed): name what it comes from.
        let pointer = if c0.is_some() {
            "/physics/eos/tait/c0"
        } else {
            "/physics/eos/tait"
        };
        let from = if c0.is_some() {
            ""
        } else {
            " (c0 = 10 × the expected maximum speed)"
        };
        if let Some(c0) = case.sound_speed().filter(|&s| s > 0.0) {
            let _ = range(c, pointer, &format!("sound speed c0{from}"), c0)
                && range(
                    c,
                    pointer,
                    &format!("stiffness B = ρ0·c0²/γ{from}"),
                    rho0 * c0 * c0 / gamma,
                );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::abnormal;

    #[test]
    fn normal_floats_only() {
        assert_eq!(abnormal(1.0), None);
        assert_eq!(abnormal(f64::MIN_POSITIVE), None);
        assert!(abnormal(5e-324).unwrap().starts_with("underflows"));
        assert!(abnormal(0.0).unwrap().starts_with("underflows"));
        assert_eq!(abnormal(f64::INFINITY).as_deref(), Some("overflows"));
        assert!(abnormal(f64::NAN).is_some());
    }
}
