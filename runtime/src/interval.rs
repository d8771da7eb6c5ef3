//! Interval arithmetic: a closed interval of reals that every operation encloses
//! outward, so that a generated solver run over boxes bounds every value it can take
//! there (what certificates are built on, `nullspace_analysis::certify`).
//!
//! Rounding is outward by one ulp after round-to-nearest: an IEEE operation is within
//! half an ulp of the exact result, so the neighbours of the rounded value bracket it.
//! `sqrt` is correctly rounded too. The transcendental functions rely on a bound of their
//! implementations' error: musl's sine and cosine (which [`Real`] uses for `f64`) and the
//! platform's `exp` and `ln` are within one ulp, and the enclosures widen by two.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Real;

/// A closed interval [lo, hi] of reals; `lo = −∞` or `hi = +∞` where unbounded.
///
/// An operation that cannot bound its result (a division by an interval holding 0, an
/// argument outside a function's domain, a NaN anywhere) returns [`Interval::ENTIRE`]:
/// an enclosure that proves nothing, but never a wrong one.
///
/// # Example
/// ```
/// use nullspace_runtime::{Interval, Real};
/// let x = Interval::new(1.0, 2.0);
/// let y = x * x - x; // every value of t² − t for t in [1, 2] lies inside
/// assert!(y.contains(0.0) && y.contains(2.0));
/// let (s, c) = Interval::new(1.5, 1.6).sin_cos(); // π/2 inside: the maximum of sin is 1
/// assert_eq!(s.hi, 1.0);
/// assert!(c.contains(0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The lower bound.
    pub lo: f64,
    /// The upper bound.
    pub hi: f64,
}

#[inline]
fn down(x: f64) -> f64 {
    x.next_down()
}

#[inline]
fn up(x: f64) -> f64 {
    x.next_up()
}

impl Interval {
    /// All the reals.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// [lo, hi]; [`ENTIRE`](Self::ENTIRE) if a bound is NaN or lo > hi.
    #[inline]
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval::ENTIRE
        }
    }

    /// The one point x.
    #[inline]
    pub fn point(x: f64) -> Interval {
        Interval::new(x, x)
    }

    /// [rn − 1 ulp, rn + 1 ulp]: what holds the exact result of one rounded operation.
    #[inline]
    fn rounded(lo: f64, hi: f64) -> Interval {
        Interval::new(down(lo), up(hi))
    }

    /// Whether x lies in it (false for NaN).
    #[inline]
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether 0 lies in it.
    #[inline]
    pub fn contains_zero(self) -> bool {
        self.contains(0.0)
    }

    /// hi − lo, rounded up.
    #[inline]
    pub fn width(self) -> f64 {
        up(self.hi - self.lo)
    }

    /// A point inside, near the middle (0 for the entire line).
    #[inline]
    pub fn mid(self) -> f64 {
        if self.lo.is_finite() && self.hi.is_finite() {
            let m = 0.5 * self.lo + 0.5 * self.hi;
            m.clamp(self.lo, self.hi)
        } else if self.lo.is_finite() {
            self.lo
        } else if self.hi.is_finite() {
            self.hi
        } else {
            0.0
        }
    }

    /// The largest |x| in it.
    #[inline]
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// The smallest |x| in it.
    pub fn mig(self) -> f64 {
        if self.contains_zero() {
            0.0
        } else {
            self.lo.abs().min(self.hi.abs())
        }
    }

    /// Whether it lies inside the interior of `outer`.
    #[inline]
    pub fn interior_of(self, outer: Interval) -> bool {
        outer.lo < self.lo && self.hi < outer.hi
    }

    /// Whether it lies inside `outer`.
    #[inline]
    pub fn subset_of(self, outer: Interval) -> bool {
        outer.lo <= self.lo && self.hi <= outer.hi
    }

    /// The common part, if any.
    #[inline]
    pub fn intersect(self, other: Interval) -> Option<Interval> {
        let (lo, hi) = (self.lo.max(other.lo), self.hi.min(other.hi));
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// The smallest interval holding both.
    pub fn hull(self, other: Interval) -> Interval {
        Interval::new(self.lo.min(other.lo), self.hi.max(other.hi))
    }

    /// The two halves, split at [`mid`](Self::mid).
    pub fn bisect(self) -> (Interval, Interval) {
        let m = self.mid();
        (Interval::new(self.lo, m), Interval::new(m, self.hi))
    }

    /// The interval with every bound pushed out by `by` (≥ 0), rounded outward.
    pub fn inflate(self, by: f64) -> Interval {
        Interval::rounded(self.lo - by, self.hi + by)
    }

    /// xᵏ for x ≥ 0 (both bounds non-negative), by repeated squaring of the interval.
    fn powi_nonnegative(self, k: u32) -> Interval {
        let (mut base, mut e, mut acc) = (self, k, Interval::point(1.0));
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base;
            }
            base = base * base;
            e >>= 1;
        }
        // products of non-negative numbers are not negative (rounding pushed lo below 0)
        Interval::new(acc.lo.max(0.0), acc.hi)
    }
}

/// Outward rounding of a sum's bounds, except a bound that is 0: with gradual underflow
/// a sum or difference that rounds to 0 is exactly 0 (IEEE 754), and keeping it so keeps
/// exact zeros exact (a derivative slot that is 0 everywhere stays a cheap 0 instead of
/// filling with subnormal numbers).
#[inline]
fn summed(lo: f64, hi: f64) -> Interval {
    let lo = if lo == 0.0 { 0.0 } else { down(lo) };
    let hi = if hi == 0.0 { 0.0 } else { up(hi) };
    Interval::new(lo, hi)
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, o: Interval) -> Interval {
        summed(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        summed(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval::new(-self.hi, -self.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        // exact zeros stay exact (0 · ∞ would be NaN): a constant 0 times anything is 0
        if (self.lo == 0.0 && self.hi == 0.0) || (o.lo == 0.0 && o.hi == 0.0) {
            return Interval::point(0.0);
        }
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        if p.iter().any(|v| v.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // a product with a point 1 (or an exact power of two) is exact, but one ulp out
        // is cheaper to keep than to decide
        Interval::rounded(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;
    #[inline]
    fn div(self, o: Interval) -> Interval {
        if o.contains_zero() {
            return Interval::ENTIRE;
        }
        let q = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        if q.iter().any(|v| v.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::rounded(lo, hi)
    }
}

/// Two ulps out: the error bound of a function within one ulp, plus the rounding of
/// the bound itself.
fn widened(lo: f64, hi: f64) -> Interval {
    Interval::new(down(down(lo)), up(up(hi)))
}

/// The integers k with kπ/2 possibly in [lo, hi] (more, never fewer), as a range; `None`
/// if there are too many to list (the interval spans a full turn anyway).
fn quarter_turns(x: Interval) -> Option<(i64, i64)> {
    const TWO_OVER_PI: f64 = core::f64::consts::FRAC_2_PI;
    let (a, b) = (x.lo * TWO_OVER_PI, x.hi * TWO_OVER_PI);
    // the products are within a few ulps of the exact x·2/π; pad by far more
    let pad = |t: f64| t.abs() * 1e-14 + 1e-300;
    let (a, b) = (a - pad(a), b + pad(b));
    if !(a.is_finite() && b.is_finite()) || b - a > 8.0 || a.abs() > 9e15 || b.abs() > 9e15 {
        return None;
    }
    Some((libm::ceil(a) as i64, libm::floor(b) as i64))
}

impl Real for Interval {
    fn from_f64(c: f64) -> Self {
        Interval::point(c)
    }

    /// Enclosures of sin and cos: the endpoints' values two ulps out, and ±1 wherever
    /// the interval may hold the angle of an extremum (kπ/2, decided with a margin that
    /// only ever adds extrema).
    fn sin_cos(self) -> (Self, Self) {
        let full = (Interval::new(-1.0, 1.0), Interval::new(-1.0, 1.0));
        let Some((k0, k1)) = quarter_turns(self) else {
            return full;
        };
        let (sl, cl) = crate::math::sin_cos(self.lo);
        let (sh, ch) = crate::math::sin_cos(self.hi);
        let (mut s, mut c) = (
            widened(sl.min(sh), sl.max(sh)),
            widened(cl.min(ch), cl.max(ch)),
        );
        for k in k0..=k1 {
            match k.rem_euclid(4) {
                0 => c.hi = 1.0,
                1 => s.hi = 1.0,
                2 => c.lo = -1.0,
                _ => s.lo = -1.0,
            }
        }
        let clamp = |v: Interval| Interval::new(v.lo.max(-1.0), v.hi.min(1.0));
        (clamp(s), clamp(c))
    }

    /// √x over the part of x that is ≥ 0 (a D that rounding pushed below 0 is still a D).
    fn sqrt(self) -> Self {
        if self.hi < 0.0 || self.lo.is_nan() {
            return Interval::ENTIRE;
        }
        let lo = if self.lo <= 0.0 {
            0.0
        } else {
            down(crate::math::sqrt(self.lo))
        };
        Interval::new(lo.max(0.0), up(crate::math::sqrt(self.hi)))
    }

    fn powi(self, k: i32) -> Self {
        if k == 0 {
            return Interval::point(1.0);
        }
        let e = k.unsigned_abs();
        let p = if e.is_multiple_of(2) {
            Interval::new(self.mig(), self.mag()).powi_nonnegative(e)
        } else if self.lo >= 0.0 {
            self.powi_nonnegative(e)
        } else if self.hi <= 0.0 {
            -(-self).powi_nonnegative(e)
        } else {
            let (lo, hi) = (
                Interval::point(-self.lo).powi_nonnegative(e),
                Interval::point(self.hi).powi_nonnegative(e),
            );
            Interval::new(-lo.hi, hi.hi)
        };
        if k < 0 { Interval::point(1.0) / p } else { p }
    }

    fn exp(self) -> Self {
        if self.lo.is_nan() || self.hi.is_nan() {
            return Interval::ENTIRE;
        }
        let v = widened(crate::math::exp(self.lo), crate::math::exp(self.hi));
        Interval::new(v.lo.max(0.0), v.hi)
    }

    /// ln x over the part of x that is > 0.
    fn ln(self) -> Self {
        if self.hi <= 0.0 || self.lo.is_nan() {
            return Interval::ENTIRE;
        }
        let lo = if self.lo <= 0.0 {
            f64::NEG_INFINITY
        } else {
            crate::math::ln(self.lo)
        };
        widened(lo, crate::math::ln(self.hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extrema_of_sine_and_cosine_are_inside() {
        use core::f64::consts::{FRAC_PI_2, PI};
        let (s, c) = Interval::new(FRAC_PI_2 - 1e-9, FRAC_PI_2 + 1e-9).sin_cos();
        assert_eq!(s.hi, 1.0);
        assert!(c.contains(0.0) && c.lo < 0.0 && c.hi > 0.0);
        let (s, c) = Interval::new(PI - 0.1, PI + 0.1).sin_cos();
        assert_eq!(c.lo, -1.0);
        assert!(s.contains(0.0));
        let (s, c) = Interval::new(-3.0 * FRAC_PI_2 - 0.2, -3.0 * FRAC_PI_2 + 0.2).sin_cos();
        assert_eq!(s.hi, 1.0);
        assert!(c.contains(0.0));
        // away from every extremum, sin and cos are monotone: no ±1
        let (s, c) = Interval::new(0.2, 0.3).sin_cos();
        assert!(s.hi < 0.31 && c.lo > 0.95 && c.hi < 0.99);
        // a full turn or more, or a huge angle whose quarter turns can't be listed
        assert_eq!(
            Interval::new(0.0, 7.0).sin_cos().0,
            Interval::new(-1.0, 1.0)
        );
        assert_eq!(
            Interval::new(1e300, 1e300).sin_cos().0,
            Interval::new(-1.0, 1.0)
        );
    }

    #[test]
    fn nothing_provable_reads_as_entire() {
        let z = Interval::new(-1.0, 1.0);
        assert_eq!(Interval::point(1.0) / z, Interval::ENTIRE);
        assert_eq!(Interval::new(-2.0, -1.0).sqrt(), Interval::ENTIRE);
        assert_eq!(Interval::new(-2.0, -1.0).ln(), Interval::ENTIRE);
        assert_eq!(Interval::new(f64::NAN, 1.0), Interval::ENTIRE);
        assert!(!Interval::ENTIRE.contains(f64::NAN));
        assert_eq!(
            Interval::point(0.0) * Interval::ENTIRE,
            Interval::point(0.0)
        );
    }

    #[test]
    fn even_powers_are_not_negative() {
        let x = Interval::new(-1.0, 2.0);
        let p = x.powi(2);
        assert!(p.lo == 0.0 && p.contains(4.0) && p.hi < 4.0 + 1e-14);
        let q = x.powi(3);
        assert!(q.contains(-1.0) && q.contains(8.0));
        assert_eq!(x.powi(-2), Interval::ENTIRE);
        let r = Interval::new(2.0, 4.0).powi(-1);
        assert!(r.contains(0.25) && r.contains(0.5) && r.lo > 0.24);
    }
}
