//! First-order Taylor models: a function over a box written as c + Σ g_k t_k with
//! t_k ∈ [−1, 1] the box's scaled coordinates, c and g_k intervals. Every nonlinear
//! step moves its remainder (bounded over the box) into c, so the enclosure's
//! overestimation shrinks with the square of the box's width, where a plain
//! [`Interval`] evaluation's shrinks only with the width: the dependency between the
//! many occurrences of each angle in a generated solver is kept to first order.
//!
//! Soundness: for each point t of the box the true value lies in C + Σ G_k t_k
//! evaluated in interval arithmetic; every operation keeps that true, by
//! subdistributivity for products and by Taylor's theorem with the Lagrange remainder
//! (f″ enclosed over the operand's whole range) for the functions.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::{Interval, Real};

/// c + Σ g_k t_k over the box, t_k ∈ [−1, 1].
///
/// # Example
/// ```
/// use nullspace_runtime::{Interval, Real, Taylor};
/// // x − x² over x ∈ [0.9, 1.1]: intervals say [−0.31, 0.29], the model far less
/// let x = Taylor::<1>::variable(Interval::new(0.9, 1.1), 0);
/// let y = (x - x * x).bound();
/// let plain = Interval::new(0.9, 1.1) - Interval::new(0.9, 1.1).powi(2);
/// assert!(y.width() < 0.5 * plain.width());
/// assert!(y.contains(0.0) && y.contains(1.1 - 1.1 * 1.1));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taylor<const K: usize> {
    /// The constant part, holding every remainder.
    pub c: Interval,
    /// The coefficient of t_k.
    pub g: [Interval; K],
}

impl<const K: usize> Taylor<K> {
    /// The same value at every point of the box.
    #[inline]
    pub fn constant(c: Interval) -> Self {
        Taylor {
            c,
            g: [Interval::point(0.0); K],
        }
    }

    /// The box's coordinate k, ranging over `x`: mid + rad · t_k.
    pub fn variable(x: Interval, k: usize) -> Self {
        let m = x.mid();
        if !(x.lo.is_finite() && x.hi.is_finite()) || k >= K {
            return Self::constant(x);
        }
        let mut v = Self::constant(Interval::point(m));
        // a radius that reaches both ends, rounded up
        v.g[k] = Interval::point((x.hi - m).max(m - x.lo).next_up());
        v
    }

    /// Σ |g_k|, rounded up: the linear part ranges over ±this.
    #[inline]
    fn spread(&self) -> f64 {
        let mut s = 0.0f64;
        for g in &self.g {
            let t = s + g.mag();
            s = if t == 0.0 { 0.0 } else { t.next_up() };
        }
        s
    }

    /// Σ g_k [−1, 1]: the range of the linear part.
    #[inline]
    fn linear(&self) -> Interval {
        let s = self.spread();
        Interval::new(-s, s)
    }

    /// An interval holding every value over the box.
    #[inline]
    pub fn bound(&self) -> Interval {
        self.c + self.linear()
    }

    /// f of the model, from f(y0) and f′(y0) enclosed at the point y0 = mid c and f″
    /// enclosed over the whole range: f(y0) + f′(y0)(y − y0) + ½ f″(ξ)(y − y0)².
    fn unary(self, f0: Interval, f1: Interval, f2: Interval, y0: f64) -> Self {
        let delta = (self.c - Interval::point(y0)) + self.linear();
        let rest = Interval::point(0.5) * f2 * delta.powi(2);
        let c = f0 + f1 * (self.c - Interval::point(y0)) + rest;
        if !(c.lo.is_finite() && c.hi.is_finite()) {
            return Self::constant(Interval::ENTIRE);
        }
        Taylor {
            c,
            g: self.g.map(|g| f1 * g),
        }
    }

    /// The point where a function is expanded: the middle of the constant part.
    fn centre(&self) -> (f64, Interval) {
        let y0 = self.c.mid();
        (y0, Interval::point(y0))
    }

    fn recip(self) -> Self {
        let range = self.bound();
        if range.contains_zero() {
            return Self::constant(Interval::ENTIRE);
        }
        let (y0, p) = self.centre();
        let one = Interval::point(1.0);
        let r0 = one / p;
        // (1/y)′ = −1/y², (1/y)″ = 2/y³
        self.unary(r0, -(r0 * r0), Interval::point(2.0) / range.powi(3), y0)
    }
}

impl<const K: usize> Add for Taylor<K> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.c = self.c + o.c;
        for (g, h) in self.g.iter_mut().zip(&o.g) {
            *g = *g + *h;
        }
        self
    }
}

impl<const K: usize> Sub for Taylor<K> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.c = self.c - o.c;
        for (g, h) in self.g.iter_mut().zip(&o.g) {
            *g = *g - *h;
        }
        self
    }
}

impl<const K: usize> Neg for Taylor<K> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.c = -self.c;
        for g in &mut self.g {
            *g = -*g;
        }
        self
    }
}

impl<const K: usize> Mul for Taylor<K> {
    type Output = Self;
    /// (c + Σ g t)(c′ + Σ g′ t) ⊂ c c′ + Σ (c g′ + c′ g) t + (Σ g t)(Σ g′ t), the last
    /// bounded over the box.
    #[inline]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.spread(), o.spread());
        // a product with an exact 0 is exact; any other is rounded up
        let quad = if a == 0.0 || b == 0.0 {
            0.0
        } else {
            (a * b).next_up()
        };
        let mut out = self;
        out.c = self.c * o.c + Interval::new(-quad, quad);
        for ((g, a), b) in out.g.iter_mut().zip(&self.g).zip(&o.g) {
            *g = self.c * *b + o.c * *a;
        }
        out
    }
}

impl<const K: usize> Div for Taylor<K> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // a / b = a · (1/b)
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

impl<const K: usize> Real for Taylor<K> {
    fn from_f64(c: f64) -> Self {
        Self::constant(Interval::point(c))
    }

    fn sin_cos(self) -> (Self, Self) {
        let (s2, c2) = self.bound().sin_cos();
        let (y0, p) = self.centre();
        let (s0, c0) = p.sin_cos();
        // sin″ = −sin, cos″ = −cos
        (self.unary(s0, c0, -s2, y0), self.unary(c0, -s0, -c2, y0))
    }

    fn sqrt(self) -> Self {
        let range = self.bound();
        if range.lo <= 0.0 {
            return Self::constant(range.sqrt());
        }
        let (y0, p) = self.centre();
        let r0 = p.sqrt();
        // √′ = 1/(2√y), √″ = −1/(4 y^{3/2})
        let f2 = -(Interval::point(0.25) / (range.sqrt() * range));
        self.unary(r0, Interval::point(0.5) / r0, f2, y0)
    }

    fn powi(self, k: i32) -> Self {
        match k {
            0 => Self::from_f64(1.0),
            1 => self,
            2 => self * self,
            _ => {
                let range = self.bound();
                let (y0, p) = self.centre();
                let kf = Interval::point(f64::from(k));
                let f1 = kf * p.powi(k - 1);
                let f2 = kf * Interval::point(f64::from(k - 1)) * range.powi(k - 2);
                self.unary(p.powi(k), f1, f2, y0)
            }
        }
    }

    fn exp(self) -> Self {
        let range = self.bound();
        let (y0, p) = self.centre();
        let e0 = p.exp();
        self.unary(e0, e0, range.exp(), y0)
    }

    fn ln(self) -> Self {
        let range = self.bound();
        if range.lo <= 0.0 {
            return Self::constant(range.ln());
        }
        let (y0, p) = self.centre();
        // ln′ = 1/y, ln″ = −1/y²
        let one = Interval::point(1.0);
        self.unary(p.ln(), one / p, -(one / range.powi(2)), y0)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) type Case<T> = (&'static str, fn(T, T) -> T, fn(f64, f64) -> f64);

    /// Functions of two variables and their f64 values, for every model's enclosure test.
    pub(crate) fn cases<T: Real>() -> [Case<T>; 9] {
        [
            ("sin", |x, y| (x + y).sin(), |x, y| (x + y).sin()),
            ("cos·x", |x, y| (x - y).cos() * x, |x, y| (x - y).cos() * x),
            (
                "sqrt",
                |x, y| (x * x + y * y).sqrt(),
                |x, y| (x * x + y * y).sqrt(),
            ),
            ("exp", |x, y| (x * y).exp(), |x, y| (x * y).exp()),
            (
                "ln",
                |x, y| (x * x + y * y).ln(),
                |x, y| (x * x + y * y).ln(),
            ),
            (
                "div",
                |x, y| x / (y * y + T::from_f64(1.0)),
                |x, y| x / (y * y + 1.0),
            ),
            ("powi 5", |x, y| (x - y).powi(5), |x, y| (x - y).powi(5)),
            (
                "powi −3",
                |x, y| (x * x + y).powi(-3),
                |x, y| (x * x + y).powi(-3),
            ),
            (
                "x² y³ − sin(xy)",
                |x, y| x * x * y.powi(3) - (x * y).sin(),
                |x, y| x * x * y.powi(3) - (x * y).sin(),
            ),
        ]
    }

    /// f at points of the box lies in the model's enclosure, for each function.
    #[test]
    fn each_function_encloses_its_values() {
        type T = Taylor<2>;
        let boxes = [
            (0.3, 0.9, -2.0, -1.2),
            (1.4, 1.7, 0.1, 0.2),
            (2.0, 2.0, -0.5, 0.5),
        ];
        for (a, b, c, d) in boxes {
            let (x, y) = (Interval::new(a, b), Interval::new(c, d));
            let (tx, ty) = (T::variable(x, 0), T::variable(y, 1));
            for (name, model, exact) in cases::<T>() {
                let e = model(tx, ty).bound();
                for i in 0..=8 {
                    for j in 0..=8 {
                        let (u, v) = (a + (b - a) * i as f64 / 8.0, c + (d - c) * j as f64 / 8.0);
                        let want = exact(u, v);
                        assert!(e.contains(want), "{name} at ({u}, {v}): {want} ∉ {e:?}");
                    }
                }
            }
        }
    }

    /// The overestimation falls with the square of the width: a tenth of the box, a
    /// hundredth of the excess over the true range.
    #[test]
    fn the_excess_shrinks_quadratically() {
        let excess = |h: f64| {
            let x = Taylor::<1>::variable(Interval::new(1.0 - h, 1.0 + h), 0);
            let y = (x.sin() * x.cos()).bound();
            // sin x cos x = sin 2x / 2 is monotone on [1 − h, 1 + h] for small h
            let exact = 0.5 * ((2.0 * (1.0 - h)).sin() - (2.0 * (1.0 + h)).sin()).abs();
            y.width() - exact
        };
        let (wide, narrow) = (excess(0.1), excess(0.01));
        assert!(wide > 0.0 && narrow > 0.0);
        assert!(narrow < wide / 50.0, "{wide:e} → {narrow:e}");
    }

    #[test]
    fn what_cannot_be_bounded_is_entire() {
        let x = Taylor::<1>::variable(Interval::new(-1.0, 1.0), 0);
        assert_eq!((Taylor::from_f64(1.0) / x).bound(), Interval::ENTIRE);
        let ln = x.ln().bound();
        assert!(ln.lo == f64::NEG_INFINITY || ln == Interval::ENTIRE);
    }
}
