//! The scalar types generated solvers compute in: `f64`, `f32` and (with `std`) the
//! dual numbers of num-dual, so that a solver can be differentiated through.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A number a generated solver can compute with: field arithmetic, sin, cos, sqrt,
/// integer powers, exp and ln.
///
/// Implemented for `f64` and `f32` (from `std` or, without it, `libm`) and, with the
/// `std` feature, for num-dual's `Dual`, `Dual2`, `Dual3`, `HyperDual` and
/// `DualVec<_, Const<K>>` over any of these, so derivatives of any generated quantity
/// with respect to joint angles *or* link lengths come from one evaluation.
///
/// # Example
/// ```
/// use nullspace_runtime::Real;
/// fn hypot<T: Real>(a: T, b: T) -> T {
///     (a * a + b * b).sqrt()
/// }
/// assert_eq!(hypot(3.0_f64, 4.0), 5.0);
/// assert_eq!(hypot(3.0_f32, 4.0), 5.0);
/// assert_eq!(<f32 as Real>::from_f64(0.5), 0.5_f32);
/// ```
pub trait Real:
    nalgebra::Scalar
    + Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The constant `c` in this type (rounded for `f32`; derivative parts zero).
    fn from_f64(c: f64) -> Self;
    /// (sin x, cos x), from one call.
    fn sin_cos(self) -> (Self, Self);
    /// [`sin_cos`](Real::sin_cos) of K values at once: generated bodies take all their
    /// joint angles' sines and cosines from one call, which `f64` computes in one
    /// branch-free block (the same numbers as K calls).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::Real;
    /// let [(s, c), (s2, c2)] = Real::sin_cos_all([0.5f64, 2.0]);
    /// assert_eq!((s, c), Real::sin_cos(0.5f64));
    /// assert_eq!((s2, c2), Real::sin_cos(2.0f64));
    /// ```
    #[inline(always)]
    fn sin_cos_all<const K: usize>(x: [Self; K]) -> [(Self, Self); K] {
        x.map(Self::sin_cos)
    }
    /// √x.
    fn sqrt(self) -> Self;
    /// xᵏ.
    fn powi(self, k: i32) -> Self;
    /// eˣ (criteria written with `exp`).
    fn exp(self) -> Self;
    /// ln x (criteria written with `ln`).
    fn ln(self) -> Self;
    /// sin x.
    #[inline]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    /// cos x.
    #[inline]
    fn cos(self) -> Self {
        self.sin_cos().1
    }
}

impl Real for f64 {
    #[inline(always)]
    fn from_f64(c: f64) -> Self {
        c
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        crate::math::sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_all<const K: usize>(x: [Self; K]) -> [(Self, Self); K] {
        crate::sincos::sin_cos_all(x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        crate::math::sqrt(self)
    }
    #[inline(always)]
    fn powi(self, k: i32) -> Self {
        crate::math::powi(self, k)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        crate::math::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        crate::math::ln(self)
    }
}

impl Real for f32 {
    #[inline(always)]
    fn from_f64(c: f64) -> Self {
        c as f32
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        #[cfg(feature = "std")]
        {
            f32::sin_cos(self)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::sincosf(self)
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::sqrt(self)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::sqrtf(self)
        }
    }
    #[inline(always)]
    fn powi(self, k: i32) -> Self {
        crate::math::repeated_squaring(self, k, 1.0)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::exp(self)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::expf(self)
        }
    }
    #[inline(always)]
    fn ln(self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::ln(self)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::logf(self)
        }
    }
}

/// One impl per num-dual type, over any inner `T: Real` (so duals of duals work).
#[cfg(feature = "std")]
macro_rules! dual_real {
    ($($ty:ty => [$($gen:tt)*]),* $(,)?) => {$(
        impl<T: Real + num_dual::DualNum $($gen)*> Real for $ty
        where
            $ty: num_dual::DualNum<InnerDual = T> + Copy,
        {
            #[inline]
            fn from_f64(c: f64) -> Self {
                <Self as num_dual::DualNum>::from_re(<T as Real>::from_f64(c))
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                num_dual::DualNum::sin_cos(&self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                num_dual::DualNum::sqrt(&self)
            }
            #[inline]
            fn powi(self, k: i32) -> Self {
                num_dual::DualNum::powi(&self, k)
            }
            #[inline]
            fn exp(self) -> Self {
                num_dual::DualNum::exp(&self)
            }
            #[inline]
            fn ln(self) -> Self {
                num_dual::DualNum::ln(&self)
            }
        }
    )*};
}

#[cfg(feature = "std")]
dual_real!(
    num_dual::Dual<T> => [],
    num_dual::Dual2<T> => [],
    num_dual::Dual3<T> => [],
    num_dual::HyperDual<T> => [],
    num_dual::DualVec<T, nalgebra::Const<K>> => [, const K: usize],
);
