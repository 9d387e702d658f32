//! Smoothing kernels `W(r, h) = σ_d / h^d · f(q)`, `q = r / h`.
//!
//! Each kernel is given by its shape `f(q)` on `0 ≤ q < ζ` (ζ the support in units of h) and its
//! normalisation σ_d, so that `∫ W dV = 1` in d dimensions.
//!
//! | kernel | f(q) | ζ | σ_1 | σ_2 | σ_3 | reference |
//! |---|---|---|---|---|---|---|
//! | cubic spline M4 | 4 − 6q² + 3q³ (q<1); (2−q)³ (q<2) | 2 | 1/6 | 5/(14π) | 1/(4π) | Monaghan & Lattanzio 1985; the notes' form |
//! | quintic spline M6 | (3−q)⁵ − 6(2−q)⁵ + 15(1−q)⁵ (each term where positive) | 3 | 1/120 | 7/(478π) | 1/(120π) | Price 2012, eq. 13 |
//! | Wendland C2 | g(q/2), g(x) = (1−x)⁴(1+4x) [1D: (1−x)³(1+3x)] | 2 | 5/8 | 7/(4π) | 21/(16π) | Dehnen & Aly 2012, Table 1 |
//! | Wendland C4 | g(q/2), g(x) = (1−x)⁶(1+6x+35x²/3) [1D: (1−x)⁵(1+5x+8x²)] | 2 | 3/4 | 9/(4π) | 495/(256π) | Dehnen & Aly 2012, Table 1 |
//!
//! The Wendland constants are Dehnen & Aly's σ for support radius H, divided by 2^d because we
//! write them with support H = 2h. The kernel is a plain enum so the hot loops are not generic
//! over it.

use crate::lane::Lane;
use std::f64::consts::PI;

/// A smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    CubicSpline,
    QuinticSpline,
    WendlandC2,
    WendlandC4,
}

impl Kernel {
    /// Every kernel, for tests and studies.
    pub const ALL: [Kernel; 4] = [
        Kernel::CubicSpline,
        Kernel::QuinticSpline,
        Kernel::WendlandC2,
        Kernel::WendlandC4,
    ];

    /// Support radius in units of h: W(r, h) = 0 for r ≥ ζ h.
    pub fn support(self) -> f64 {
        match self {
            Kernel::QuinticSpline => 3.0,
            _ => 2.0,
        }
    }

    /// Normalisation σ_d for dimension `d` (1, 2 or 3).
    #[inline(always)]
    pub fn sigma(self, d: usize) -> f64 {
        match (self, d) {
            (Kernel::CubicSpline, 1) => 1.0 / 6.0,
            (Kernel::CubicSpline, 2) => 5.0 / (14.0 * PI),
            (Kernel::CubicSpline, _) => 1.0 / (4.0 * PI),
            (Kernel::QuinticSpline, 1) => 1.0 / 120.0,
            (Kernel::QuinticSpline, 2) => 7.0 / (478.0 * PI),
            (Kernel::QuinticSpline, _) => 1.0 / (120.0 * PI),
            (Kernel::WendlandC2, 1) => 5.0 / 8.0,
            (Kernel::WendlandC2, 2) => 7.0 / (4.0 * PI),
            (Kernel::WendlandC2, _) => 21.0 / (16.0 * PI),
            (Kernel::WendlandC4, 1) => 3.0 / 4.0,
            (Kernel::WendlandC4, 2) => 9.0 / (4.0 * PI),
            (Kernel::WendlandC4, _) => 495.0 / (256.0 * PI),
        }
    }

    /// The shape f(q) and its derivative f'(q), for dimension `d`.
    #[inline(always)]
    pub fn shape(self, q: f64, d: usize) -> (f64, f64) {
        match self {
            Kernel::CubicSpline => {
                if q < 1.0 {
                    (4.0 - 6.0 * q * q + 3.0 * q * q * q, q * (9.0 * q - 12.0))
                } else if q < 2.0 {
                    let t = 2.0 - q;
                    (t * t * t, -3.0 * t * t)
                } else {
                    (0.0, 0.0)
                }
            }
            Kernel::QuinticSpline => {
                let mut f = 0.0;
                let mut df = 0.0;
                let mut add = |t: f64, c: f64| {
                    if t > 0.0 {
                        let t2 = t * t;
                        f += c * t2 * t2 * t;
                        df -= 5.0 * c * t2 * t2;
                    }
                };
                add(3.0 - q, 1.0);
                add(2.0 - q, -6.0);
                add(1.0 - q, 15.0);
                (f, df)
            }
            Kernel::WendlandC2 => {
                let x = 0.5 * q;
                if x >= 1.0 {
                    return (0.0, 0.0);
                }
                let t = 1.0 - x;
                if d == 1 {
                    (t * t * t * (1.0 + 3.0 * x), 0.5 * (-12.0 * x * t * t))
                } else {
                    let t3 = t * t * t;
                    (t3 * t * (1.0 + 4.0 * x), 0.5 * (-20.0 * x * t3))
                }
            }
            Kernel::WendlandC4 => {
                let x = 0.5 * q;
                if x >= 1.0 {
                    return (0.0, 0.0);
                }
                let t = 1.0 - x;
                let t2 = t * t;
                let t4 = t2 * t2;
                if d == 1 {
                    (
                        t4 * t * (1.0 + 5.0 * x + 8.0 * x * x),
                        0.5 * (-14.0 * x * (1.0 + 4.0 * x) * t4),
                    )
                } else {
                    (
                        t4 * t2 * (1.0 + 6.0 * x + 35.0 / 3.0 * x * x),
                        0.5 * (-56.0 / 3.0 * x * (1.0 + 5.0 * x) * t4 * t),
                    )
                }
            }
        }
    }

    /// f'(q) of four separations at once (the pair loop's lanes, `forces/packed.rs`): in each
    /// lane the same operations in the same order as [`Kernel::shape`]'s, so the same value
    /// bit for bit; a branch not taken is computed and discarded.
    #[inline(always)]
    pub fn dshape_lanes<L: Lane>(self, q: L, d: usize) -> L {
        let zero = L::ZERO;
        let c = L::splat;
        match self {
            Kernel::CubicSpline => {
                let inner = q * (c(9.0) * q - c(12.0));
                let t = c(2.0) - q;
                let outer = c(-3.0) * t * t;
                q.cmp_lt(c(1.0))
                    .blend(inner, q.cmp_lt(c(2.0)).blend(outer, zero))
            }
            Kernel::QuinticSpline => {
                let mut df = zero;
                for (t, k) in [(c(3.0) - q, 1.0), (c(2.0) - q, -6.0), (c(1.0) - q, 15.0)] {
                    let t2 = t * t;
                    // Subtracting +0 where the term is off leaves df as it is, −0 included.
                    df -= t.cmp_gt(zero).blend(c(5.0 * k) * t2 * t2, zero);
                }
                df
            }
            Kernel::WendlandC2 => {
                let x = c(0.5) * q;
                let t = c(1.0) - x;
                let df = if d == 1 {
                    c(0.5) * (c(-12.0) * x * t * t)
                } else {
                    let t3 = t * t * t;
                    c(0.5) * (c(-20.0) * x * t3)
                };
                x.cmp_ge(c(1.0)).blend(zero, df)
            }
            Kernel::WendlandC4 => {
                let x = c(0.5) * q;
                let t = c(1.0) - x;
                let t2 = t * t;
                let t4 = t2 * t2;
                let df = if d == 1 {
                    c(0.5) * (c(-14.0) * x * (c(1.0) + c(4.0) * x) * t4)
                } else {
                    c(0.5) * (c(-56.0 / 3.0) * x * (c(1.0) + c(5.0) * x) * t4 * t)
                };
                x.cmp_ge(c(1.0)).blend(zero, df)
            }
        }
    }

    /// W(r, h) in dimension `d`.
    #[inline(always)]
    pub fn w(self, r: f64, h: f64, d: usize) -> f64 {
        let hinv = 1.0 / h;
        self.sigma(d) * hinv.powi(d as i32) * self.shape(r * hinv, d).0
    }

    /// ∂W/∂r (≤ 0); `∇_a W_ab = ∂W/∂r · r_ab / |r_ab|`.
    #[inline(always)]
    pub fn dw_dr(self, r: f64, h: f64, d: usize) -> f64 {
        let hinv = 1.0 / h;
        self.sigma(d) * hinv.powi(d as i32 + 1) * self.shape(r * hinv, d).1
    }

    /// ∂W/∂r from `1/h` (for loops that hold it per particle): the same value as
    /// [`Kernel::dw_dr`] without its division.
    #[inline(always)]
    pub fn dw_dr_hinv(self, r: f64, hinv: f64, d: usize) -> f64 {
        self.dw_dr_factor(hinv, d) * self.shape(r * hinv, d).1
    }

    /// σ_d / h^(d+1) from `1/h`: ∂W/∂r is this times f'(r/h) (the same value as
    /// [`Kernel::dw_dr_hinv`] when multiplied so), for loops that hold it per particle.
    #[inline(always)]
    pub fn dw_dr_factor(self, hinv: f64, d: usize) -> f64 {
        self.sigma(d) * hinv.powi(d as i32 + 1)
    }

    /// ∂W/∂h = −σ_d / h^(d+1) · (d f(q) + q f'(q)).
    #[inline(always)]
    pub fn dw_dh(self, r: f64, h: f64, d: usize) -> f64 {
        let hinv = 1.0 / h;
        let q = r * hinv;
        let (f, df) = self.shape(q, d);
        -self.sigma(d) * hinv.powi(d as i32 + 1) * (d as f64 * f + q * df)
    }

    /// W, ∂W/∂r and ∂W/∂h together, sharing one shape evaluation.
    #[inline(always)]
    pub fn eval(self, r: f64, h: f64, d: usize) -> KernelValue {
        let hinv = 1.0 / h;
        let q = r * hinv;
        let (f, df) = self.shape(q, d);
        let norm = self.sigma(d) * hinv.powi(d as i32);
        KernelValue {
            w: norm * f,
            dw_dr: norm * hinv * df,
            dw_dh: -norm * hinv * (d as f64 * f + q * df),
        }
    }
}

/// The kernel and its derivatives at one separation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelValue {
    pub w: f64,
    pub dw_dr: f64,
    pub dw_dh: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use wide::{f32x4, f64x4};

    /// ∫ g(r) dV over all space by the midpoint rule in the radial coordinate, with the
    /// d-dimensional shell measure (2, 2πr, 4πr²).
    fn radial_integral(d: usize, support: f64, g: impl Fn(f64) -> f64) -> f64 {
        let n = 200_000;
        let dr = support / n as f64;
        let shell = |r: f64| match d {
            1 => 2.0,
            2 => 2.0 * PI * r,
            _ => 4.0 * PI * r * r,
        };
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                g(r) * shell(r) * dr
            })
            .sum()
    }

    #[test]
    fn every_kernel_is_normalised_in_every_dimension() {
        for k in Kernel::ALL {
            for d in 1..=3 {
                for h in [0.37, 1.0, 2.5] {
                    let m0 = radial_integral(d, k.support() * h, |r| k.w(r, h, d));
                    assert!((m0 - 1.0).abs() < 1e-8, "{k:?} d={d} h={h}: ∫W = {m0}");
                }
            }
        }
    }

    #[test]
    fn second_moment_and_gradient_are_consistent() {
        // ∫ r ∂W/∂r dV = −d ∫ W dV = −d (integration by parts), a check of f' against f.
        for k in Kernel::ALL {
            for d in 1..=3 {
                let h = 0.8;
                let m = radial_integral(d, k.support() * h, |r| r * k.dw_dr(r, h, d));
                assert!((m + d as f64).abs() < 1e-6, "{k:?} d={d}: {m}");
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for k in Kernel::ALL {
            for d in 1..=3 {
                let h = 1.3;
                for i in 1..60 {
                    let r = i as f64 * k.support() * h / 60.0;
                    let e = 1e-6;
                    let fd_r = (k.w(r + e, h, d) - k.w(r - e, h, d)) / (2.0 * e);
                    let fd_h = (k.w(r, h + e, d) - k.w(r, h - e, d)) / (2.0 * e);
                    let v = k.eval(r, h, d);
                    assert!((v.dw_dr - fd_r).abs() < 1e-6, "{k:?} d={d} r={r}");
                    assert!((v.dw_dh - fd_h).abs() < 1e-6, "{k:?} d={d} r={r}");
                    let same = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(1e-300);
                    assert!(same(v.w, k.w(r, h, d)));
                    assert!(same(v.dw_dr, k.dw_dr(r, h, d)));
                    assert!(same(v.dw_dh, k.dw_dh(r, h, d)));
                }
            }
        }
    }

    #[test]
    fn the_lanes_derivative_is_the_scalar_one_bit_for_bit() {
        // Separations across the whole support and past it, its edges and the spline joints
        // included, four at a time in every order of lanes.
        for k in Kernel::ALL {
            for d in 1..=3 {
                let zeta = k.support();
                let mut qs: Vec<f64> = (0..=997).map(|i| i as f64 * 1.1 * zeta / 997.0).collect();
                qs.extend([0.0, 1.0, 2.0, 3.0, zeta, f64::from_bits(zeta.to_bits() - 1)]);
                for pack in qs.chunks(4).filter(|p| p.len() == 4) {
                    let lanes = k.dshape_lanes(f64x4::new([pack[0], pack[1], pack[2], pack[3]]), d);
                    for (q, got) in pack.iter().zip(lanes.to_array()) {
                        let want = k.shape(*q, d).1;
                        assert_eq!(got.to_bits(), want.to_bits(), "{k:?} d={d} q={q}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_f32_lanes_derivative_is_the_scalar_one_to_f32_round_off() {
        // The same operations in f32 (sph.precision "mixed"): each lane is within a few f32
        // roundings (2^-24 each) of f'(q), on the scale of f' itself. Near the support's edge
        // `2 − q` loses the bits q had, so the bound is relative to max |f'|, not to f'(q).
        for k in Kernel::ALL {
            for d in 1..=3 {
                let zeta = k.support();
                let qs: Vec<f64> = (0..1000).map(|i| i as f64 * 1.1 * zeta / 999.0).collect();
                let scale = match k {
                    Kernel::QuinticSpline => 960.0,
                    _ => qs
                        .iter()
                        .map(|&q| k.shape(q, d).1.abs())
                        .fold(0.0, f64::max),
                };
                for pack in qs.chunks(4) {
                    let q = [pack[0], pack[1], pack[2], pack[3]];
                    // The lane sees q rounded to f32, as the loop's separations are.
                    let lanes = k.dshape_lanes(f32x4::new(q.map(|q| q as f32)), d).to_f64();
                    for (q, got) in q.iter().zip(lanes) {
                        let want = k.shape(f64::from(*q as f32), d).1;
                        let err = (got - want).abs() / scale;
                        assert!(
                            err < 16.0 * f64::from(f32::EPSILON),
                            "{k:?} d={d} q={q}: {err:e}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn kernels_vanish_at_the_support_and_decrease() {
        for k in Kernel::ALL {
            for d in 1..=3 {
                assert_eq!(k.w(k.support(), 1.0, d), 0.0);
                assert_eq!(k.w(k.support() + 0.1, 1.0, d), 0.0);
                assert!(k.w(0.0, 1.0, d) > 0.0);
                assert!(k.dw_dr(0.5, 1.0, d) < 0.0);
                assert_eq!(k.dw_dr(0.0, 1.0, d), 0.0);
            }
        }
    }
}
