//! Linear temporal stability of a compressible shear layer `U(y) = U0 tanh(y/a)` at uniform
//! density and temperature: the growth rate of a mode `e^{ik(x − ct)}`, `σ = k Im c`.
//!
//! The pressure perturbation obeys (linearised Euler, isentropic, Lees & Lin 1946; the
//! "compressible Rayleigh equation", e.g. Blumen, Drazin & Billings 1975, JFM 71:305, eq. 2.6)
//!
//! `p'' − 2U'/(U − c) p' − k² [1 − (U − c)²/c_s²] p = 0`,
//!
//! with `p ∝ e^{∓βy}`, `β² = k² [1 − (±U0 − c)²/c_s²]`, `Re β > 0`, far from the layer. The
//! eigenvalue c is found by shooting from both sides to y = 0 and a secant iteration on the
//! Wronskian. As `c_s → ∞` this is Rayleigh's equation (Michalke 1964, JFM 19:543: the largest
//! rate of the tanh layer is 0.1897 U0/a at ka = 0.4446); as `a → 0` the vortex sheet
//! (Miles 1958, Landau & Lifshitz §84): `(c/c_s)² = M² + 1 − √(1 + 4M²)`, `M = U0/c_s`.

use nalgebra::Complex;

type C = Complex<f64>;

/// Half-width of the integration interval, in layer thicknesses: `tanh(12) = 1 − 8e-11`.
const REACH: f64 = 12.0;
/// RK4 steps on each side of the layer; the eigenvalue converges as steps⁻⁴ (1e-10 here).
const STEPS: usize = 4000;

/// The growth rate σ (1/s) of wavenumber `k` on the layer `U0 tanh(y/a)` in a gas of sound
/// speed `sound_speed` (∞ for the incompressible limit); `None` when the mode is stable or the
/// iteration does not converge.
pub fn tanh_layer_growth_rate(k: f64, u0: f64, a: f64, sound_speed: f64) -> Option<f64> {
    let sheet = vortex_sheet_speed(u0, sound_speed)?;
    if a == 0.0 {
        return Some(k * sheet);
    }
    // Start from the sheet, reduced as Rayleigh's small-ka expansion c_i ≈ U0 (1 − ka).
    let mut c0 = C::new(0.0, sheet * (1.0 - k * a).max(0.2));
    let mut c1 = c0 * 1.02;
    let (mut f0, mut f1) = (
        mismatch(c0, k, u0, a, sound_speed),
        mismatch(c1, k, u0, a, sound_speed),
    );
    for _ in 0..60 {
        let dc = f1 * (c1 - c0) / (f1 - f0);
        if !dc.re.is_finite() || !dc.im.is_finite() {
            return None;
        }
        (c0, f0) = (c1, f1);
        c1 -= dc;
        f1 = mismatch(c1, k, u0, a, sound_speed);
        if dc.norm() <= 1e-13 * u0 {
            return (c1.im > 0.0).then_some(k * c1.im);
        }
    }
    None
}

/// Im c of the compressible vortex sheet ±U0 (the unstable root), `None` when supersonic
/// enough to be stable (`U0 ≥ √2 c_s`).
pub fn vortex_sheet_speed(u0: f64, sound_speed: f64) -> Option<f64> {
    if !sound_speed.is_finite() {
        return Some(u0);
    }
    let m2 = (u0 / sound_speed).powi(2);
    // z = (c/c_s)² = m² + 1 − √(1 + 4m²), written as m² − 4m²/(1 + √(1 + 4m²)) to keep
    // precision as M → 0 (and at c_s = ∞, m = 0).
    let z = m2 - 4.0 * m2 / (1.0 + (1.0 + 4.0 * m2).sqrt());
    (z < 0.0).then(|| (-z).sqrt() * sound_speed)
}

/// `p_l p_r' − p_l' p_r` at y = 0, the two solutions decaying away from the layer.
fn mismatch(c: C, k: f64, u0: f64, a: f64, cs: f64) -> C {
    let reach = REACH * a;
    let beta =
        |u: f64| (C::from(k * k) * (C::from(1.0) - (C::from(u) - c).powi(2) / (cs * cs))).sqrt();
    let bl = beta(-u0);
    let br = beta(u0);
    let left = integrate(-reach, [C::from(1.0), bl], c, k, u0, a, cs);
    let right = integrate(reach, [C::from(1.0), -br], c, k, u0, a, cs);
    left[0] * right[1] - left[1] * right[0]
}

/// RK4 of `[p, p']` from `y0` to 0.
fn integrate(y0: f64, mut f: [C; 2], c: C, k: f64, u0: f64, a: f64, cs: f64) -> [C; 2] {
    let rhs = |y: f64, f: [C; 2]| -> [C; 2] {
        let t = (y / a).tanh();
        let u = u0 * t;
        let du = u0 * (1.0 - t * t) / a;
        let w = C::from(u) - c;
        let q = C::from(k * k) * (C::from(1.0) - w * w / (cs * cs));
        [f[1], f[1] * (2.0 * du) / w + q * f[0]]
    };
    let h = -y0 / STEPS as f64;
    let add = |f: [C; 2], d: [C; 2], s: f64| [f[0] + d[0] * s, f[1] + d[1] * s];
    let mut y = y0;
    for _ in 0..STEPS {
        let k1 = rhs(y, f);
        let k2 = rhs(y + 0.5 * h, add(f, k1, 0.5 * h));
        let k3 = rhs(y + 0.5 * h, add(f, k2, 0.5 * h));
        let k4 = rhs(y + h, add(f, k3, h));
        for i in 0..2 {
            f[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
        }
        y += h;
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Michalke (1964): the most unstable mode of the incompressible tanh layer, ka = 0.4446,
    /// grows at 0.1897 U0/a (4 digits tabulated).
    #[test]
    fn incompressible_tanh_layer_matches_michalke() {
        let s = tanh_layer_growth_rate(0.4446, 1.0, 1.0, f64::INFINITY).unwrap();
        assert!((s - 0.1897).abs() < 1e-4, "{s}");
    }

    /// A layer much thinner than the wavelength grows at the vortex sheet's rate k U0 (the
    /// correction is O(ka): 0.2 % at ka = 1e-3, Rayleigh's expansion).
    #[test]
    fn thin_layer_tends_to_the_sheet() {
        let k = 2.0 * std::f64::consts::PI;
        let s = tanh_layer_growth_rate(k, 0.5, 1.6e-4, f64::INFINITY).unwrap();
        assert!((s / (k * 0.5) - 1.0).abs() < 3e-3, "{s}");
        // And compressible: the same limit against the sheet's closed form at M = 0.25.
        let sc = tanh_layer_growth_rate(k, 0.5, 1.6e-4, 2.0).unwrap();
        let sheet = k * vortex_sheet_speed(0.5, 2.0).unwrap();
        assert!((sc / sheet - 1.0).abs() < 3e-3, "{sc} {sheet}");
    }

    /// The sheet's closed form: Im c → U0 (1 − M²) for small M, and stability from M = √2.
    #[test]
    fn vortex_sheet_closed_form() {
        let m = 1e-3;
        let ci = vortex_sheet_speed(m, 1.0).unwrap();
        assert!((ci / m - (1.0 - m * m)).abs() < 1e-9, "{ci}");
        // At M = 0.5: z = 0.25 + 1 − √2 = −0.16421, Im c = 0.40523 c_s.
        let ci = vortex_sheet_speed(0.5, 1.0).unwrap();
        assert!((ci - (2.0f64.sqrt() - 1.25).sqrt()).abs() < 1e-14, "{ci}");
        assert!(vortex_sheet_speed(1.5, 1.0).is_none());
    }

    /// Compressibility slows the layer: the rate falls monotonically with the Mach number.
    #[test]
    fn compressibility_reduces_the_rate() {
        let k = 2.0 * std::f64::consts::PI;
        let rates: Vec<f64> = [f64::INFINITY, 8.0, 4.0, 2.0]
            .iter()
            .map(|&cs| tanh_layer_growth_rate(k, 0.5, 0.025, cs).unwrap())
            .collect();
        assert!(rates.windows(2).all(|w| w[1] < w[0]), "{rates:?}");
    }
}
