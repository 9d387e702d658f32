//! Exact Riemann solver for the one-dimensional Euler equations of an ideal gas,
//! p = (γ − 1) ρ e, used as the reference solution for shock-tube tests.
//!
//! Follows E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
//! 3rd ed. (Springer, 2009), chapter 4: the pressure function f_K (§4.2, §4.3.1),
//! Newton–Raphson iteration for p* (§4.3.2), the complete wave pattern and its
//! sampling (§4.4–§4.5) and vacuum generation (§4.6.3).

use std::fmt;

/// Upper bound on Newton–Raphson iterations for p*.
const MAX_ITERATIONS: usize = 100;
/// Relative pressure change that ends the iteration (Toro's CHA criterion, §4.3.2).
const TOLERANCE: f64 = 1e-12;

/// Primitive variables of a 1D ideal-gas state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrimitiveState {
    pub density: f64,
    pub velocity: f64,
    pub pressure: f64,
}

impl PrimitiveState {
    /// Specific internal energy p / ((γ − 1) ρ); 0 in vacuum.
    pub fn internal_energy(&self, gamma: f64) -> f64 {
        if self.density > 0.0 {
            self.pressure / ((gamma - 1.0) * self.density)
        } else {
            0.0
        }
    }
}

/// Why a Riemann problem could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum RiemannError {
    /// A data state or γ is unphysical; the message names the quantity.
    InvalidState(String),
    /// Newton–Raphson for p* did not meet the tolerance.
    NoConvergence { iterations: usize },
}

impl fmt::Display for RiemannError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidState(msg) => write!(f, "invalid Riemann problem: {msg}"),
            Self::NoConvergence { iterations } => write!(f, "no p* after {iterations} iterations"),
        }
    }
}

impl std::error::Error for RiemannError {}

/// One of the two non-linear waves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wave {
    /// Shock moving at `speed` (Toro eqs. 4.52, 4.59).
    Shock { speed: f64 },
    /// Rarefaction fan from `head` (next to the data state) to `tail` (next to the star
    /// region, or the vacuum front) (Toro eqs. 4.55, 4.62; §4.6 for vacuum).
    Rarefaction { head: f64, tail: f64 },
}

/// The solved Riemann problem: star state, wave pattern and sampling.
#[derive(Debug, Clone)]
pub struct ExactRiemann {
    left: PrimitiveState,
    right: PrimitiveState,
    gamma: f64,
    p_star: f64,
    u_star: f64,
    /// ρ*_L, ρ*_R.
    rho_star: [f64; 2],
    /// Left and right waves.
    waves: [Wave; 2],
    vacuum: bool,
}

impl ExactRiemann {
    /// Solves the Riemann problem with data `left` | `right`.
    ///
    /// Vacuum is generated when the pressure positivity condition (Toro eq. 4.40) fails,
    /// i.e. 2(a_L + a_R)/(γ − 1) <= u_R − u_L (eq. 4.82); otherwise p* is the root of
    /// f(p) = f_L + f_R + Δu (eq. 4.5), found by Newton–Raphson (eq. 4.44) from
    /// Toro's adaptive guess (eqs. 4.46–4.48), and u* follows from eq. (4.9).
    /// Errors on non-finite or non-positive density/pressure, or gamma <= 1.
    pub fn solve(
        left: PrimitiveState,
        right: PrimitiveState,
        gamma: f64,
    ) -> Result<Self, RiemannError> {
        if !gamma.is_finite() || gamma <= 1.0 {
            let msg = format!("gamma must be finite and greater than 1, got {gamma}");
            return Err(RiemannError::InvalidState(msg));
        }
        validate("left", &left)?;
        validate("right", &right)?;
        let (l, r) = (Side::new(left, gamma, -1.0), Side::new(right, gamma, 1.0));
        let du = right.velocity - left.velocity;
        let vacuum = 2.0 * (l.a + r.a) / (gamma - 1.0) <= du;
        let (p_star, u_star, rho_star, waves) = if vacuum {
            // §4.6.3: two rarefactions whose tails are the vacuum fronts (§4.6.1–4.6.2)
            // S*L = u_L + 2a_L/(γ − 1) and S*R = u_R − 2a_R/(γ − 1).
            let waves = [l.vacuum_fan(), r.vacuum_fan()];
            let u = 0.5 * (tail(waves[0]) + tail(waves[1]));
            (0.0, u, [0.0; 2], waves)
        } else {
            let p = newton(&l, &r, du)?;
            let u = 0.5 * (left.velocity + right.velocity) + 0.5 * (r.f(p).0 - l.f(p).0);
            let rho = [l.star_density(p), r.star_density(p)];
            (p, u, rho, [l.wave(p, u), r.wave(p, u)])
        };
        Ok(Self {
            left,
            right,
            gamma,
            p_star,
            u_star,
            rho_star,
            waves,
            vacuum,
        })
    }

    /// Ratio of specific heats γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Star-region pressure p* (root of eq. 4.5); 0 when vacuum is generated.
    pub fn star_pressure(&self) -> f64 {
        self.p_star
    }

    /// Star-region velocity u* (eq. 4.9); with vacuum, the mean of the front speeds.
    pub fn star_velocity(&self) -> f64 {
        self.u_star
    }

    /// Density between the left wave and the contact (eqs. 4.50, 4.53); 0 in vacuum.
    pub fn star_density_left(&self) -> f64 {
        self.rho_star[0]
    }

    /// Density between the contact and the right wave (eqs. 4.57, 4.60); 0 in vacuum.
    pub fn star_density_right(&self) -> f64 {
        self.rho_star[1]
    }

    /// The left wave, speeds in x/t units.
    pub fn left_wave(&self) -> Wave {
        self.waves[0]
    }

    /// The right wave, speeds in x/t units.
    pub fn right_wave(&self) -> Wave {
        self.waves[1]
    }

    /// Speed of the contact discontinuity, u* (same convention as `star_velocity`).
    pub fn contact_speed(&self) -> f64 {
        self.u_star
    }

    /// True when the data violate the pressure positivity condition (eq. 4.40).
    pub fn vacuum(&self) -> bool {
        self.vacuum
    }

    /// The similarity solution at s = (x − x0)/t (Toro §4.5, Fig. 4.14). Inside a
    /// generated vacuum, density and pressure are 0 and the velocity is s, which is
    /// continuous with the fans at the vacuum fronts.
    pub fn sample(&self, s: f64) -> PrimitiveState {
        if self.vacuum && s >= tail(self.waves[0]) && s <= tail(self.waves[1]) {
            return prim(0.0, s, 0.0);
        }
        // With vacuum u* lies between the fronts, so this still picks the right side.
        let k = usize::from(s > self.u_star);
        let (data, wave) = ([self.left, self.right][k], self.waves[k]);
        let sign = if k == 0 { -1.0 } else { 1.0 };
        // sign·(s − c) > 0: s lies farther out than speed c, towards the data state.
        match wave {
            Wave::Shock { speed } if sign * (s - speed) >= 0.0 => data,
            Wave::Rarefaction { head, .. } if sign * (s - head) >= 0.0 => data,
            Wave::Rarefaction { tail, .. } if sign * (s - tail) > 0.0 || self.vacuum => {
                Side::new(data, self.gamma, sign).fan(s)
            }
            _ => prim(self.rho_star[k], self.u_star, self.p_star),
        }
    }

    /// The solution at position x and time t for a diaphragm at x0; t <= 0 gives the
    /// initial state (left for x < x0, right otherwise).
    pub fn at(&self, x: f64, t: f64, x0: f64) -> PrimitiveState {
        if t > 0.0 {
            self.sample((x - x0) / t)
        } else if x < x0 {
            self.left
        } else {
            self.right
        }
    }
}

/// Shorthand constructor.
fn prim(density: f64, velocity: f64, pressure: f64) -> PrimitiveState {
    PrimitiveState {
        density,
        velocity,
        pressure,
    }
}

/// Where a wave ends on the star (or vacuum) side.
fn tail(wave: Wave) -> f64 {
    match wave {
        Wave::Shock { speed } => speed,
        Wave::Rarefaction { tail, .. } => tail,
    }
}

/// Rejects non-finite values and non-positive density or pressure.
fn validate(name: &str, w: &PrimitiveState) -> Result<(), RiemannError> {
    let fields = [
        ("density", w.density, true),
        ("velocity", w.velocity, false),
        ("pressure", w.pressure, true),
    ];
    for (what, v, positive) in fields {
        if !v.is_finite() || (positive && v <= 0.0) {
            let need = if positive { " and positive" } else { "" };
            let msg = format!("{name} {what} must be finite{need}, got {v}");
            return Err(RiemannError::InvalidState(msg));
        }
    }
    Ok(())
}

/// One data state K with its sound speed a_K and orientation `sign` (−1 left, +1 right).
struct Side {
    w: PrimitiveState,
    a: f64,
    sign: f64,
    gamma: f64,
}

impl Side {
    fn new(w: PrimitiveState, gamma: f64, sign: f64) -> Self {
        let a = (gamma * w.pressure / w.density).sqrt();
        Self { w, a, sign, gamma }
    }

    /// f_K(p) and f_K'(p): eqs. (4.6)/(4.7) with A_K, B_K of eq. (4.8); f_K' eq. (4.37).
    fn f(&self, p: f64) -> (f64, f64) {
        let (g, pk) = (self.gamma, self.w.pressure);
        if p > pk {
            let a = 2.0 / ((g + 1.0) * self.w.density);
            let b = (g - 1.0) / (g + 1.0) * pk;
            let q = (a / (p + b)).sqrt();
            ((p - pk) * q, q * (1.0 - 0.5 * (p - pk) / (p + b)))
        } else {
            // (p/p_K)^z − 1 via exp_m1 keeps precision when z = (γ − 1)/(2γ) is small.
            let f = 2.0 * self.a / (g - 1.0) * ((p / pk).ln() * (g - 1.0) / (2.0 * g)).exp_m1();
            let df = (p / pk).powf(-(g + 1.0) / (2.0 * g)) / (self.w.density * self.a);
            (f, df)
        }
    }

    /// ρ*_K behind a shock (eqs. 4.50, 4.57) or across a rarefaction (eqs. 4.53, 4.60).
    fn star_density(&self, p_star: f64) -> f64 {
        let (g, ratio) = (self.gamma, p_star / self.w.pressure);
        if ratio > 1.0 {
            let m = (g - 1.0) / (g + 1.0);
            self.w.density * (ratio + m) / (m * ratio + 1.0)
        } else {
            self.w.density * ratio.powf(1.0 / g)
        }
    }

    /// Shock speed (eqs. 4.52, 4.59) or rarefaction head and tail (eqs. 4.55, 4.62,
    /// with a*_K from eqs. 4.54, 4.61).
    fn wave(&self, p_star: f64, u_star: f64) -> Wave {
        let (g, ratio) = (self.gamma, p_star / self.w.pressure);
        if ratio > 1.0 {
            let m = ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
            let speed = self.w.velocity + self.sign * self.a * m;
            Wave::Shock { speed }
        } else {
            let head = self.w.velocity + self.sign * self.a;
            let tail = u_star + self.sign * self.a * ratio.powf((g - 1.0) / (2.0 * g));
            Wave::Rarefaction { head, tail }
        }
    }

    /// Rarefaction into vacuum (§4.6): tail at the front u_K − sign·2a_K/(γ − 1).
    fn vacuum_fan(&self) -> Wave {
        let head = self.w.velocity + self.sign * self.a;
        let tail = self.w.velocity - self.sign * 2.0 * self.a / (self.gamma - 1.0);
        Wave::Rarefaction { head, tail }
    }

    /// The state inside the fan at s: eq. (4.56) on the left, eq. (4.63) on the right.
    fn fan(&self, s: f64) -> PrimitiveState {
        let (g, w) = (self.gamma, self.w);
        let c = 2.0 / (g + 1.0) - self.sign * (g - 1.0) / ((g + 1.0) * self.a) * (w.velocity - s);
        let c = c.max(0.0); // rounding at a vacuum front must not give NaN
        let u = 2.0 / (g + 1.0) * (-self.sign * self.a + 0.5 * (g - 1.0) * w.velocity + s);
        let rho = w.density * c.powf(2.0 / (g - 1.0));
        prim(rho, u, w.pressure * c.powf(2.0 * g / (g - 1.0)))
    }
}

/// Newton–Raphson for the root of f(p) = f_L(p) + f_R(p) + Δu (eqs. 4.5, 4.44), stopped
/// when the relative change 2|p_k − p_{k−1}|/(p_k + p_{k−1}) drops below `TOLERANCE`.
/// If the two-rarefaction value p_TR (eq. 4.46) is below both data pressures it is the
/// exact root and is returned as is; this also covers p* too small for Newton in f64.
fn newton(l: &Side, r: &Side, du: f64) -> Result<f64, RiemannError> {
    let (g, pl, pr) = (l.gamma, l.w.pressure, r.w.pressure);
    let z = (g - 1.0) / (2.0 * g);
    let num = l.a + r.a - 0.5 * (g - 1.0) * du; // > 0 without vacuum
    let p_tr = (num / (l.a / pl.powf(z) + r.a / pr.powf(z))).powf(1.0 / z);
    if p_tr <= pl.min(pr) {
        return Ok(p_tr);
    }
    let mut p = initial_guess(l, r, du, p_tr);
    for _ in 0..MAX_ITERATIONS {
        let ((f_l, df_l), (f_r, df_r)) = (l.f(p), r.f(p));
        let mut next = p - (f_l + f_r + du) / (df_l + df_r);
        if next.is_nan() || next <= 0.0 {
            // f is increasing and concave (§4.3.1), so a step below zero only comes from
            // above the root: move towards zero instead.
            next = 0.1 * p;
        }
        let change = 2.0 * (next - p).abs() / (next + p);
        p = next;
        if change < TOLERANCE && p.is_finite() {
            return Ok(p);
        }
    }
    let iterations = MAX_ITERATIONS;
    Err(RiemannError::NoConvergence { iterations })
}

/// Toro's adaptive initial guess (§4.3.2): PVRS p_PV (eq. 4.47) when the pressure ratio
/// is small and p_PV lies between the data pressures, else the two-rarefaction p_TR
/// (eq. 4.46, exact for two rarefactions) if p_PV < p_min, else the two-shock p_TS
/// (eq. 4.48) evaluated at p_PV.
fn initial_guess(l: &Side, r: &Side, du: f64, p_tr: f64) -> f64 {
    let (g, pl, pr) = (l.gamma, l.w.pressure, r.w.pressure);
    let (p_min, p_max) = (pl.min(pr), pl.max(pr));
    let p_pv = (0.5 * (pl + pr) - 0.125 * du * (l.w.density + r.w.density) * (l.a + r.a)).max(0.0);
    let guess = if p_max / p_min <= 2.0 && p_min <= p_pv && p_pv <= p_max {
        p_pv
    } else if p_pv < p_min {
        p_tr
    } else {
        let weight = |k: &Side| {
            let b = (g - 1.0) / (g + 1.0) * k.w.pressure;
            (2.0 / ((g + 1.0) * k.w.density) / (b + p_pv)).sqrt()
        };
        let (w_l, w_r) = (weight(l), weight(r));
        (w_l * pl + w_r * pr - du) / (w_l + w_r)
    };
    guess.max(TOLERANCE * p_min) // also replaces a NaN
}

#[cfg(test)]
mod tests {
    use super::*;

    const GAMMA: f64 = 1.4;
    const VACUUM_CASE: [f64; 6] = [1.0, -4.0, 0.4, 1.0, 4.0, 0.4];

    fn pair(d: [f64; 6]) -> (PrimitiveState, PrimitiveState) {
        (prim(d[0], d[1], d[2]), prim(d[3], d[4], d[5]))
    }

    fn mirror(w: PrimitiveState) -> PrimitiveState {
        prim(w.density, -w.velocity, w.pressure)
    }

    fn solve((l, r): (PrimitiveState, PrimitiveState)) -> ExactRiemann {
        ExactRiemann::solve(l, r, GAMMA).expect("valid problem")
    }

    /// Toro Table 4.1 data, tests 1–5 (left | right).
    fn toro_tests() -> [(PrimitiveState, PrimitiveState); 5] {
        [
            (prim(1.0, 0.0, 1.0), prim(0.125, 0.0, 0.1)),
            (prim(1.0, -2.0, 0.4), prim(1.0, 2.0, 0.4)),
            (prim(1.0, 0.0, 1000.0), prim(1.0, 0.0, 0.01)),
            (prim(1.0, 0.0, 0.01), prim(1.0, 0.0, 100.0)),
            (
                prim(5.99924, 19.5975, 460.894),
                prim(5.99242, -6.19633, 46.095),
            ),
        ]
    }

    /// Relative closeness, with an absolute floor of `tol` for values near zero.
    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn toro_table_4_2() {
        // (p*, u*, ρ*L, ρ*R) as printed in Table 4.2, and the decimals printed.
        let table: [([f64; 4], [i32; 4]); 5] = [
            ([0.30313, 0.92745, 0.42632, 0.26557], [5, 5, 5, 5]),
            ([0.00189, 0.0, 0.02185, 0.02185], [5, 5, 5, 5]),
            ([460.894, 19.5975, 0.57506, 5.99924], [3, 4, 5, 5]),
            ([46.0950, -6.19633, 5.99242, 0.57511], [4, 5, 5, 5]),
            ([1691.64, 8.68975, 14.2823, 31.0426], [2, 5, 4, 4]),
        ];
        for (i, (data, (want, digits))) in toro_tests().into_iter().zip(table).enumerate() {
            let sol = solve(data);
            let (p, u) = (sol.star_pressure(), sol.star_velocity());
            let got = [p, u, sol.star_density_left(), sol.star_density_right()];
            for j in 0..4 {
                // Printed values are rounded, so the exact value lies within half a unit
                // of the last printed digit (ours is converged to ~1e-12 relative); 1e-9
                // absorbs decimal conversion. Exception: test 5's printed p* and u* are
                // 4e-6 and 3e-6 (relative) off the exact root, consistent with Toro's
                // 1e-6 iteration tolerance, so they get 1e-5 relative; a 30-digit
                // bisection of eq. (4.5) gives the values checked below.
                let tol = if i == 4 && j < 2 {
                    1e-5 * want[j].abs()
                } else {
                    0.5 * 10f64.powi(-digits[j]) + 1e-9
                };
                assert!((got[j] - want[j]).abs() <= tol, "test {}: {got:?}", i + 1);
            }
            assert!(i != 4 || (close(p, 1691.6469554, 1e-10) && close(u, 8.6897744116, 1e-10)));
            assert!(!sol.vacuum());
        }
    }

    #[test]
    fn sod_wave_speeds_and_initial_state() {
        let sol = solve(toro_tests()[0]);
        let Wave::Shock { speed } = sol.right_wave() else {
            panic!("no shock")
        };
        // Published to 5 decimals (1.75216); the brief asks for 1e-5.
        assert!((speed - 1.75216).abs() < 1e-5, "shock speed {speed}");
        let Wave::Rarefaction { head, tail } = sol.left_wave() else {
            panic!("no fan")
        };
        assert!(close(head, -(1.4f64).sqrt(), 1e-14) && tail < sol.contact_speed());
        assert_eq!(sol.at(0.5, 0.0, 0.5), toro_tests()[0].1);
        assert_eq!(sol.at(0.49, 0.0, 0.5), toro_tests()[0].0);
        assert_eq!(sol.at(0.7, 0.2, 0.5), sol.sample(1.0));
        assert!(close(toro_tests()[0].0.internal_energy(GAMMA), 2.5, 1e-15));
    }

    #[test]
    fn rankine_hugoniot_across_shocks() {
        let mut shocks = 0;
        for sol in toro_tests().map(solve) {
            for wave in [sol.left_wave(), sol.right_wave()] {
                let Wave::Shock { speed: s } = wave else {
                    continue;
                };
                shocks += 1;
                // States sampled just either side of the shock, through the public API.
                let eps = 1e-9 * (1.0 + s.abs());
                let (a, b) = (sol.sample(s - eps), sol.sample(s + eps));
                let mass = |w: PrimitiveState| w.density * (w.velocity - s);
                let momentum = |w: PrimitiveState| mass(w) * w.velocity + w.pressure;
                let energy = |w: PrimitiveState| {
                    let e = w.density * (w.internal_energy(GAMMA) + 0.5 * w.velocity.powi(2));
                    (e + w.pressure) * w.velocity - s * e
                };
                // The fluxes come from p* (converged to ~1e-12) and u* (eq. 4.9, off by
                // the residual of eq. 4.5): 1e-9 relative leaves margin, while a wrong
                // formula would show up at O(1). Check the jump is real, too.
                assert!((a.density - b.density).abs() > 1e-3, "no jump at {s}");
                assert!(close(mass(a), mass(b), 1e-9), "mass flux at {s}");
                assert!(
                    close(momentum(a), momentum(b), 1e-9),
                    "momentum flux at {s}"
                );
                assert!(close(energy(a), energy(b), 1e-9), "energy flux at {s}");
            }
        }
        assert_eq!(shocks, 5); // one each in tests 1, 3, 4; two in test 5
    }

    #[test]
    fn riemann_invariants_constant_through_fans() {
        let mut fans = 0;
        for (l, r) in toro_tests() {
            let sol = solve((l, r));
            for (data, wave, sign) in [(l, sol.left_wave(), -1.0), (r, sol.right_wave(), 1.0)] {
                let Wave::Rarefaction { head, tail } = wave else {
                    continue;
                };
                fans += 1;
                // Invariants across the fan (Toro §4.4): entropy p/ρ^γ and
                // u − sign·2a/(γ − 1); and self-similarity u + sign·a = s.
                let a = |w: PrimitiveState| (GAMMA * w.pressure / w.density).sqrt();
                let riemann = |w: PrimitiveState| w.velocity - sign * 2.0 * a(w) / (GAMMA - 1.0);
                let entropy = |w: PrimitiveState| w.pressure / w.density.powf(GAMMA);
                for k in 1..20 {
                    let s = head + (tail - head) * f64::from(k) / 20.0;
                    let w = sol.sample(s);
                    // Closed-form fan: only rounding error (~1e-15) is expected.
                    assert!(close(riemann(w), riemann(data), 1e-12), "invariant at {s}");
                    assert!(close(entropy(w), entropy(data), 1e-12), "entropy at {s}");
                    assert!(close(w.velocity + sign * a(w), s, 1e-12), "u ± a at {s}");
                }
                // Continuous with the data state at the head and the star state at the tail.
                let (at_head, at_tail) = (
                    sol.sample(head - sign * 1e-10),
                    sol.sample(tail + sign * 1e-10),
                );
                assert!(close(at_head.pressure, data.pressure, 1e-8));
                assert!(close(at_tail.pressure, sol.star_pressure(), 1e-8));
                assert!(close(at_tail.velocity, sol.star_velocity(), 1e-8));
            }
        }
        assert_eq!(fans, 5); // one each in tests 1, 3, 4; two in test 2
    }

    #[test]
    fn mirrored_problem_gives_mirrored_solution() {
        for (l, r) in toro_tests().into_iter().chain([pair(VACUUM_CASE)]) {
            let (a, b) = (solve((l, r)), solve((mirror(r), mirror(l))));
            // Same arithmetic with the order of the sums swapped: agreement to rounding.
            assert!(close(a.star_pressure(), b.star_pressure(), 1e-12));
            assert!(close(a.star_velocity(), -b.star_velocity(), 1e-12));
            assert!(close(a.star_density_left(), b.star_density_right(), 1e-12));
            assert_eq!(a.vacuum(), b.vacuum());
            // A grid offset so that no point sits on a wave to within rounding.
            for k in 0..=800 {
                let s = -40.0 + 0.1 * f64::from(k) + 0.012_345;
                let (wa, wb) = (a.sample(s), mirror(b.sample(-s)));
                let ok = close(wa.density, wb.density, 1e-9)
                    && close(wa.velocity, wb.velocity, 1e-9)
                    && close(wa.pressure, wb.pressure, 1e-9);
                assert!(ok, "s = {s}: {wa:?} vs {wb:?}");
            }
        }
    }

    #[test]
    fn vacuum_generation() {
        let sol = solve(pair(VACUUM_CASE));
        assert!(sol.vacuum());
        assert_eq!((sol.star_pressure(), sol.star_velocity()), (0.0, 0.0));
        let middle = sol.sample(0.0);
        assert_eq!((middle.density, middle.pressure), (0.0, 0.0));
        assert_eq!(middle.internal_energy(GAMMA), 0.0);
        assert_eq!(sol.at(1.0, 2.0, 1.0), middle);
        let Wave::Rarefaction { head, tail } = sol.left_wave() else {
            panic!("no fan")
        };
        let a = (GAMMA * 0.4f64).sqrt(); // front at u_L + 2a/(γ − 1) = −4 + 5a
        assert!(close(head, -4.0 - a, 1e-14) && close(tail, -4.0 + 5.0 * a, 1e-14));
        for k in 0..=1000 {
            let w = sol.sample(-10.0 + 0.02 * f64::from(k));
            let finite = w.density.is_finite() && w.velocity.is_finite() && w.pressure.is_finite();
            assert!(finite && w.density >= 0.0 && w.pressure >= 0.0, "{w:?}");
        }
        assert!(sol.sample(tail - 1e-6).density < 1e-6); // continuous into the vacuum
    }

    #[test]
    fn invalid_inputs_are_rejected() {
        let good = prim(1.0, 0.0, 1.0);
        let cases = [
            (prim(-1.0, 0.0, 1.0), good, GAMMA, "left density"),
            (good, prim(1.0, 0.0, f64::NAN), GAMMA, "right pressure"),
            (good, prim(1.0, f64::INFINITY, 1.0), GAMMA, "right velocity"),
            (good, good, 1.0, "gamma"),
            (good, good, f64::NAN, "gamma"),
        ];
        for (l, r, g, name) in cases {
            match ExactRiemann::solve(l, r, g) {
                Err(e @ RiemannError::InvalidState(_)) => assert!(e.to_string().contains(name)),
                other => panic!("expected InvalidState naming {name}, got {other:?}"),
            }
        }
    }
}
