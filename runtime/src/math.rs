//! The few float functions that `core` lacks, from `std` when it is there and from
//! `libm` (a pure-Rust port of musl's) otherwise. Generated code reaches them through
//! [`Real`](crate::Real), so one derive serves both `std` and `no_std` users.

/// √x.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// (sin x, cos x): musl's, inlined (crate::sincos), with or without `std`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    crate::sincos::sin_cos(x)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::exp(x)
    }
}

/// ln x.
#[inline]
pub fn ln(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.ln()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::log(x)
    }
}

/// The nearest integer (halves away from zero).
#[inline]
pub fn round(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.round()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::round(x)
    }
}

/// xᵏ by repeated squaring (exact for small k; what `f64::powi` does for constant k).
#[inline]
pub fn powi(x: f64, k: i32) -> f64 {
    repeated_squaring(x, k, 1.0)
}

/// xᵏ by repeated squaring in any field type with unit `one`, so f32 and f64 round alike.
#[inline]
pub(crate) fn repeated_squaring<T>(x: T, k: i32, one: T) -> T
where
    T: Copy + core::ops::Mul<Output = T> + core::ops::Div<Output = T>,
{
    let (mut base, mut e, mut acc) = (if k < 0 { one / x } else { x }, k.unsigned_abs(), one);
    while e > 0 {
        if e & 1 == 1 {
            acc = acc * base;
        }
        base = base * base;
        e >>= 1;
    }
    acc
}
