//! Four values in SIMD lanes, of either precision: the type the plain pair loop's arithmetic
//! (`forces/packed.rs`) and the terms it calls (kernels, viscosities, δ-SPH) are written in,
//! so that one body of code runs in `f64x4` (the default, bit for bit the scalar loop) and in
//! `f32x4` (`sph.precision: "mixed"`: half the register width per pack, so half the packed
//! instructions in the portable build).

use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Sub, SubAssign};

use wide::{f32x4, f64x4, CmpGe, CmpGt, CmpLe, CmpLt};

/// Four lanes of one float type. A comparison gives a mask (every bit of a lane set or none),
/// which [`Lane::blend`] and [`Lane::move_mask`] read.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + SubAssign
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
{
    const ZERO: Self;
    /// A mask lane's "true".
    const TRUE: Self;
    /// `x` in every lane, rounded to the lane's precision.
    fn splat(x: f64) -> Self;
    /// Four values, rounded to the lane's precision.
    fn from_f64(v: [f64; 4]) -> Self;
    /// Four f64 values (the search's separations), rounded to the lane's precision.
    fn from_f64x4(v: f64x4) -> Self;
    /// Four values from a mask's bits (bit i for lane i).
    fn mask(bits: [bool; 4]) -> Self {
        let t = Self::TRUE;
        let z = Self::ZERO;
        Self::select4(bits, t, z)
    }
    /// Lane i of `t` where `bits[i]`, of `f` elsewhere.
    fn select4(bits: [bool; 4], t: Self, f: Self) -> Self;
    /// The lanes, widened to f64 (exactly).
    fn to_f64(self) -> [f64; 4];
    fn sqrt(self) -> Self;
    fn cmp_lt(self, other: Self) -> Self;
    fn cmp_gt(self, other: Self) -> Self;
    fn cmp_le(self, other: Self) -> Self;
    fn cmp_ge(self, other: Self) -> Self;
    /// Lane i of `t` where this mask's lane i is set, of `f` elsewhere.
    fn blend(self, t: Self, f: Self) -> Self;
    /// The mask's lanes as bits, lane i in bit i.
    fn move_mask(self) -> i32;
}

/// The methods both lane types take from `wide` as they are.
macro_rules! wide_lane_ops {
    ($t:ident) => {
        #[inline(always)]
        fn select4(bits: [bool; 4], t: Self, f: Self) -> Self {
            let (t, f) = (t.to_array(), f.to_array());
            $t::new(std::array::from_fn(|i| if bits[i] { t[i] } else { f[i] }))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            $t::sqrt(self)
        }
        #[inline(always)]
        fn cmp_lt(self, other: Self) -> Self {
            CmpLt::cmp_lt(self, other)
        }
        #[inline(always)]
        fn cmp_gt(self, other: Self) -> Self {
            CmpGt::cmp_gt(self, other)
        }
        #[inline(always)]
        fn cmp_le(self, other: Self) -> Self {
            CmpLe::cmp_le(self, other)
        }
        #[inline(always)]
        fn cmp_ge(self, other: Self) -> Self {
            CmpGe::cmp_ge(self, other)
        }
        #[inline(always)]
        fn blend(self, t: Self, f: Self) -> Self {
            $t::blend(self, t, f)
        }
        #[inline(always)]
        fn move_mask(self) -> i32 {
            $t::move_mask(self)
        }
    };
}

impl Lane for f64x4 {
    const ZERO: Self = f64x4::ZERO;
    const TRUE: Self = f64x4::new([f64::from_bits(u64::MAX); 4]);
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn from_f64(v: [f64; 4]) -> Self {
        f64x4::new(v)
    }
    #[inline(always)]
    fn from_f64x4(v: f64x4) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64(self) -> [f64; 4] {
        self.to_array()
    }
    wide_lane_ops!(f64x4);
}

impl Lane for f32x4 {
    const ZERO: Self = f32x4::ZERO;
    const TRUE: Self = f32x4::new([f32::from_bits(u32::MAX); 4]);
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f32x4::splat(x as f32)
    }
    #[inline(always)]
    fn from_f64(v: [f64; 4]) -> Self {
        f32x4::new(v.map(|x| x as f32))
    }
    #[inline(always)]
    fn from_f64x4(v: f64x4) -> Self {
        Self::from_f64(v.to_array())
    }
    #[inline(always)]
    fn to_f64(self) -> [f64; 4] {
        self.to_array().map(f64::from)
    }
    wide_lane_ops!(f32x4);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check<L: Lane>() {
        let a = L::from_f64([1.0, -2.0, 4.0, 0.0]);
        let b = L::splat(1.0);
        assert_eq!((a + b).to_f64(), [2.0, -1.0, 5.0, 1.0]);
        assert_eq!(a.cmp_lt(b).move_mask(), 0b1010);
        assert_eq!(a.cmp_ge(b).move_mask(), 0b0101);
        assert_eq!(a.cmp_gt(b).move_mask(), 0b0100);
        assert_eq!(a.cmp_le(b).move_mask(), 0b1011);
        assert_eq!(a.cmp_lt(b).blend(a, b).to_f64(), [1.0, -2.0, 1.0, 0.0]);
        assert_eq!(L::mask([true, false, false, true]).move_mask(), 0b1001);
        assert_eq!(
            L::from_f64([4.0, 9.0, 0.0, 2.25]).sqrt().to_f64(),
            [2.0, 3.0, 0.0, 1.5]
        );
    }

    #[test]
    fn both_precisions_do_the_same_lane_operations() {
        check::<f64x4>();
        check::<f32x4>();
        // f32 rounds what it is given.
        assert_eq!(f32x4::splat(0.1).to_f64()[0], f64::from(0.1f32));
    }
}
