//! The floating-point element type of the networks.
//!
//! Training runs in `f32`; the finite-difference tests run the very same code in `f64`.
//! [`Scalar`] is sealed: the matrix kernels (ours and the `gemm` crate's) exist for exactly
//! these two types, so no other type can reach them.

use std::fmt::{Debug, Display};
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    /// Restricts [`super::Scalar`] to `f32` and `f64`.
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point element type the networks, Adam and Polyak averaging run on: `f32` or `f64`.
///
/// The method names mirror the inherent methods of `f32`/`f64`, so generic code reads like
/// ordinary float code (`x.tanh()`, `T::from_f64(0.5)`).
pub trait Scalar:
    sealed::Sealed
    + Copy
    + Default
    + PartialOrd
    + Debug
    + Display
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// Additive identity, `0.0`.
    const ZERO: Self;
    /// Multiplicative identity, `1.0`.
    const ONE: Self;
    /// Smallest positive normal value (`f32::MIN_POSITIVE`); anything nearer zero is
    /// subnormal, and subnormal arithmetic is up to a hundred times slower on x86.
    const MIN_POSITIVE: Self;
    /// Conversion from `f64` (rounds to nearest for `f32`).
    fn from_f64(v: f64) -> Self;
    /// Conversion to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Conversion from `f32` (exact).
    fn from_f32(v: f32) -> Self;
    /// Conversion to `f32` (rounds to nearest for `f64`).
    fn to_f32(self) -> f32;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `e^self`.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// The larger of the two (the other one if one is NaN, as `f32::max`).
    fn max(self, o: Self) -> Self;
    /// The smaller of the two (the other one if one is NaN, as `f32::min`).
    fn min(self, o: Self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// `self * a + b` with one rounding. Fast only where the CPU has FMA and the caller was
    /// compiled for it; otherwise a slow software fallback, so hot loops use [`Scalar::mul_add_fast`].
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `self * a + b`, fused when `FUSED` is true, else two roundings. The kernels pass
    /// `FUSED = true` only inside functions compiled with the FMA target feature.
    #[inline(always)]
    fn mul_add_fast<const FUSED: bool>(self, a: Self, b: Self) -> Self {
        if FUSED {
            self.mul_add(a, b)
        } else {
            self * a + b
        }
    }
}

macro_rules! impl_scalar {
    ($t:ty) => {
        impl Scalar for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const MIN_POSITIVE: Self = <$t>::MIN_POSITIVE;
            #[inline(always)]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_f32(v: f32) -> Self {
                v as $t
            }
            #[inline(always)]
            fn to_f32(self) -> f32 {
                self as f32
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            #[inline(always)]
            fn tanh(self) -> Self {
                <$t>::tanh(self)
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                <$t>::max(self, o)
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                <$t>::mul_add(self, a, b)
            }
        }
    };
}

impl_scalar!(f32);
impl_scalar!(f64);

#[cfg(test)]
mod tests {
    use super::*;

    fn roundtrip<T: Scalar>() {
        assert_eq!(T::from_f64(0.5).to_f64(), 0.5);
        assert_eq!(T::ZERO + T::ONE, T::ONE);
        assert_eq!(T::from_f64(4.0).sqrt().to_f64(), 2.0);
        assert_eq!(T::from_f64(-3.0).abs().to_f64(), 3.0);
        assert!(!T::from_f64(f64::NAN).is_finite());
        assert_eq!(
            T::from_f64(2.0)
                .mul_add_fast::<false>(T::from_f64(3.0), T::ONE)
                .to_f64(),
            7.0
        );
        assert_eq!(
            T::from_f64(2.0)
                .mul_add_fast::<true>(T::from_f64(3.0), T::ONE)
                .to_f64(),
            7.0
        );
        assert_eq!(T::from_f64(2.0).max(T::ONE).to_f64(), 2.0);
        assert_eq!(T::from_f64(2.0).min(T::ONE).to_f64(), 1.0);
    }

    #[test]
    fn scalar_ops_f32_f64() {
        roundtrip::<f32>();
        roundtrip::<f64>();
    }
}
