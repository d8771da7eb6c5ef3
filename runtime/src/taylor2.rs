//! Second-order Taylor models: a function over a box written as
//! c + Σ g_k t_k + Σ_{i≤j} h_ij t_i t_j with t_k ∈ [−1, 1] the box's scaled coordinates
//! and c, g, h intervals. Products keep the quadratic terms and bound only the cubic and
//! quartic ones into c, and each function moves its third-order Lagrange remainder into
//! c, so the overestimation shrinks with the cube of the box's width ([`Taylor`] is
//! first order: the square). On the wide boxes where a certificate starts this is what
//! decides them: the dependency between the many occurrences of an angle is kept to
//! second order.
//!
//! Soundness: for each point t of the box the true value lies in the model evaluated at
//! t in interval arithmetic; products by subdistributivity, functions by Taylor's
//! theorem, f‴ enclosed over the operand's whole range.
//!
//! [`Taylor`]: crate::Taylor

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::{Interval, Real, Taylor};

/// c + Σ g_k t_k + Σ_{i≤j} h_ij t_i t_j over the box, t_k ∈ [−1, 1] (coordinates past the 31st
/// are taken as constants over their range).
///
/// # Example
/// ```
/// use nullspace_runtime::{Interval, Real, Taylor, Taylor2};
/// // sin x cos x over x ∈ [0.5, 0.9]: the second-order model is tighter than the first
/// let x = Interval::new(0.5, 0.9);
/// let two = Taylor2::<1>::variable(x, 0);
/// let one = Taylor::<1>::variable(x, 0);
/// let (s2, c2) = two.sin_cos();
/// let (s1, c1) = one.sin_cos();
/// let (b2, b1) = ((s2 * c2).bound(), (s1 * c1).bound());
/// assert!(b2.width() < b1.width());
/// assert!(b2.contains(0.5 * (2.0_f64 * 0.9).sin()) && b2.contains(0.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taylor2<const K: usize> {
    /// The constant part, holding every remainder.
    c: Interval,
    /// The coefficient of t_k.
    g: [Interval; K],
    /// The coefficient of t_i t_j, i ≤ j (below the diagonal: 0).
    h: [[Interval; K]; K],
    /// The coordinates the model depends on (bit k for t_k): every g_k and h_kj outside
    /// it is 0, so products of the generated solvers' sparse terms skip them.
    on: u32,
}

const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };

/// a + b rounded up, keeping an exact 0 exact.
#[inline]
fn add_up(a: f64, b: f64) -> f64 {
    let t = a + b;
    if t == 0.0 { 0.0 } else { t.next_up() }
}

/// a · b rounded up (both non-negative), keeping an exact 0 exact.
#[inline]
fn mul_up(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        (a * b).next_up()
    }
}

/// The set bits of `m`, lowest first.
#[inline]
fn bits(mut m: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        if m == 0 {
            return None;
        }
        let i = m.trailing_zeros() as usize;
        m &= m - 1;
        Some(i)
    })
}

/// Σ of `n` non-negative terms summed in round-to-nearest, made an upper bound: the
/// computed sum's relative error is below (n − 1) u (Higham, *Accuracy and stability*,
/// 4.2), so one product by 1 + 2 n ε covers it (an exact 0 stays 0).
#[inline]
fn sum_up(sum: f64, n: usize) -> f64 {
    if sum == 0.0 {
        0.0
    } else {
        (sum * (1.0 + 2.0 * n as f64 * f64::EPSILON)).next_up()
    }
}

/// The range of g t + h t² over t ∈ [−1, 1], for every g ∈ `g` and h ∈ `h`: the hull
/// of the ends h ± g and, where the vertex t = −g/(2h) may lie inside, of its value
/// −g²/(4h). Bounding t² by [0, 1] and t by [−1, 1] apart would lose |h| on a monotone
/// quadratic, which is what keeps a model's excess from shrinking with the cube of
/// the width.
#[inline]
fn quadratic(g: Interval, h: Interval) -> Interval {
    if h == ZERO {
        return Interval::new(-g.mag(), g.mag());
    }
    let ends = (h + g).hull(h - g);
    if g.mig() >= 2.0 * h.mag() {
        return ends;
    }
    if h.contains_zero() {
        return Interval::new(h.lo.min(0.0), h.hi.max(0.0)) + Interval::new(-g.mag(), g.mag());
    }
    ends.hull(-(g.powi(2) / (Interval::point(4.0) * h)))
}

impl<const K: usize> Taylor2<K> {
    /// The same value at every point of the box.
    #[inline]
    pub fn constant(c: Interval) -> Self {
        Taylor2 {
            c,
            g: [ZERO; K],
            h: [[ZERO; K]; K],
            on: 0,
        }
    }

    /// The box's coordinate k, ranging over `x`: mid + rad · t_k.
    pub fn variable(x: Interval, k: usize) -> Self {
        if k >= K.min(31) {
            // past the slots a mask tracks: the whole range, as Taylor's k ≥ K
            return Self::constant(x);
        }
        let t = Taylor::<K>::variable(x, k);
        let on = if t.g[k] == ZERO { 0 } else { 1 << k };
        Taylor2 {
            c: t.c,
            g: t.g,
            h: [[ZERO; K]; K],
            on,
        }
    }

    /// Σ |g_k| and Σ |h_ij|, rounded up: the linear part ranges over ±the first, the
    /// quadratic over ±the second.
    #[inline]
    fn spreads(&self) -> (f64, f64) {
        let (mut lin, mut quad, mut n) = (0.0, 0.0, 0);
        for i in bits(self.on) {
            lin += self.g[i].mag();
            for j in bits(self.on >> i) {
                quad += self.h[i][i + j].mag();
                n += 1;
            }
        }
        (sum_up(lin, K), sum_up(quad, n))
    }

    /// The range of Σ g t + Σ h t t over the box: each g_i t_i + h_ii t_i² by its own
    /// range over t_i ∈ [−1, 1] ([`quadratic`]), each t_i t_j (i < j) over [−1, 1].
    #[inline]
    fn varying(&self) -> Interval {
        let mut s = ZERO;
        let (mut off, mut n) = (0.0, 0);
        for i in bits(self.on) {
            s = s + quadratic(self.g[i], self.h[i][i]);
            for j in bits(self.on >> (i + 1)) {
                off += self.h[i][i + 1 + j].mag();
                n += 1;
            }
        }
        let off = sum_up(off, n);
        s + Interval::new(-off, off)
    }

    /// An interval holding every value over the box.
    #[inline]
    pub fn bound(&self) -> Interval {
        self.c + self.varying()
    }

    /// The first-order model holding this one: the quadratic part bounded into c.
    pub fn linearised(&self) -> Taylor<K> {
        let mut quad = Self::constant(self.c);
        quad.h = self.h;
        quad.on = self.on;
        Taylor {
            c: quad.bound(),
            g: self.g,
        }
    }

    /// Every coefficient times the interval s.
    #[inline]
    fn scale(mut self, s: Interval) -> Self {
        self.c = self.c * s;
        for i in bits(self.on) {
            self.g[i] = self.g[i] * s;
            for j in bits(self.on >> i) {
                self.h[i][i + j] = self.h[i][i + j] * s;
            }
        }
        self
    }

    /// f of the model, from f(y0), f′(y0) and f″(y0) enclosed at the point y0 = mid c and
    /// f‴ over the whole range Y: f(y0) + f′(y0) d + ½ f″(y0) d² + ⅙ f‴(ξ) d³, d = y − y0.
    fn unary(self, f: [Interval; 3], f3: Interval, y0: f64, range: Interval) -> Self {
        let mut d = self;
        d.c = self.c - Interval::point(y0);
        let spread = range - Interval::point(y0);
        let rest = f3 * spread.powi(3) / Interval::point(6.0);
        let mut out = d.scale(f[1]) + (d * d).scale(f[2] * Interval::point(0.5));
        out.c = out.c + f[0] + rest;
        if !(out.c.lo.is_finite() && out.c.hi.is_finite()) {
            return Self::constant(Interval::ENTIRE);
        }
        out
    }

    fn centre(&self) -> (f64, Interval) {
        let y0 = self.c.mid();
        (y0, Interval::point(y0))
    }

    fn recip(self) -> Self {
        let range = self.bound();
        if range.contains_zero() {
            return Self::constant(Interval::ENTIRE);
        }
        if self.on == 0 {
            return Self::constant(Interval::point(1.0) / self.c);
        }
        let (y0, p) = self.centre();
        let r = Interval::point(1.0) / p;
        let r2 = r * r;
        // (1/y)′ = −1/y², ″ = 2/y³, ‴ = −6/y⁴
        let f3 = -(Interval::point(6.0) / range.powi(4));
        self.unary([r, -r2, Interval::point(2.0) * r2 * r], f3, y0, range)
    }
}

impl<const K: usize> Add for Taylor2<K> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.c = self.c + o.c;
        for i in bits(o.on) {
            self.g[i] = self.g[i] + o.g[i];
            for j in bits(o.on >> i) {
                self.h[i][i + j] = self.h[i][i + j] + o.h[i][i + j];
            }
        }
        self.on |= o.on;
        self
    }
}

impl<const K: usize> Sub for Taylor2<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<const K: usize> Neg for Taylor2<K> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        // exact, where a product by −1 would round outward
        self.c = -self.c;
        for i in bits(self.on) {
            self.g[i] = -self.g[i];
            for j in bits(self.on >> i) {
                self.h[i][i + j] = -self.h[i][i + j];
            }
        }
        self
    }
}

impl<const K: usize> Mul for Taylor2<K> {
    type Output = Self;
    /// (c + L + Q)(c′ + L′ + Q′) ⊂ c c′ + (c L′ + c′ L) + (c Q′ + c′ Q + L L′), with
    /// L Q′ + Q L′ + Q Q′ bounded over the box by the spreads.
    #[inline]
    fn mul(self, o: Self) -> Self {
        // a constant factor is exact scaling (the tapes' link lengths, most products)
        if o.on == 0 {
            return self.scale(o.c);
        }
        if self.on == 0 {
            return o.scale(self.c);
        }
        let ((la, qa), (lb, qb)) = (self.spreads(), o.spreads());
        let high = add_up(add_up(mul_up(la, qb), mul_up(qa, lb)), mul_up(qa, qb));
        let mut out = Self::constant(self.c * o.c + Interval::new(-high, high));
        out.on = self.on | o.on;
        for i in bits(out.on) {
            out.g[i] = self.c * o.g[i] + o.c * self.g[i];
            for j in bits(out.on >> i) {
                let j = i + j;
                let cross = if i == j {
                    self.g[i] * o.g[i]
                } else {
                    self.g[i] * o.g[j] + self.g[j] * o.g[i]
                };
                out.h[i][j] = self.c * o.h[i][j] + o.c * self.h[i][j] + cross;
            }
        }
        out
    }
}

impl<const K: usize> Div for Taylor2<K> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // a / b = a · (1/b)
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

impl<const K: usize> Real for Taylor2<K> {
    fn from_f64(c: f64) -> Self {
        Self::constant(Interval::point(c))
    }

    fn sin_cos(self) -> (Self, Self) {
        if self.on == 0 {
            let (s, c) = self.c.sin_cos();
            return (Self::constant(s), Self::constant(c));
        }
        let range = self.bound();
        let (s3, c3) = range.sin_cos();
        let (y0, p) = self.centre();
        let (s0, c0) = p.sin_cos();
        // sin′ = cos, ″ = −sin, ‴ = −cos; cos′ = −sin, ″ = −cos, ‴ = sin
        (
            self.unary([s0, c0, -s0], -c3, y0, range),
            self.unary([c0, -s0, -c0], s3, y0, range),
        )
    }

    fn sqrt(self) -> Self {
        let range = self.bound();
        if range.lo <= 0.0 || self.on == 0 {
            return Self::constant(range.sqrt());
        }
        let (y0, p) = self.centre();
        let r = p.sqrt();
        // √′ = 1/(2√y), ″ = −1/(4 y^{3/2}), ‴ = 3/(8 y^{5/2})
        let f1 = Interval::point(0.5) / r;
        let f2 = -(Interval::point(0.25) / (p * r));
        let f3 = Interval::point(0.375) / (range.sqrt() * range.powi(2));
        self.unary([r, f1, f2], f3, y0, range)
    }

    fn powi(self, k: i32) -> Self {
        match k {
            0 => Self::from_f64(1.0),
            1 => self,
            2 => self * self,
            3 => self * self * self,
            _ if self.on == 0 => Self::constant(self.c.powi(k)),
            _ => {
                let range = self.bound();
                let (y0, p) = self.centre();
                let kf = |j: i32| Interval::point(f64::from(j));
                let f1 = kf(k) * p.powi(k - 1);
                let f2 = kf(k) * kf(k - 1) * p.powi(k - 2);
                let f3 = kf(k) * kf(k - 1) * kf(k - 2) * range.powi(k - 3);
                self.unary([p.powi(k), f1, f2], f3, y0, range)
            }
        }
    }

    fn exp(self) -> Self {
        if self.on == 0 {
            return Self::constant(self.c.exp());
        }
        let range = self.bound();
        let (y0, p) = self.centre();
        let e = p.exp();
        self.unary([e, e, e], range.exp(), y0, range)
    }

    fn ln(self) -> Self {
        let range = self.bound();
        if range.lo <= 0.0 || self.on == 0 {
            return Self::constant(range.ln());
        }
        let (y0, p) = self.centre();
        let r = Interval::point(1.0) / p;
        // ln′ = 1/y, ″ = −1/y², ‴ = 2/y³
        let f3 = Interval::point(2.0) / range.powi(3);
        self.unary([p.ln(), r, -(r * r)], f3, y0, range)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type T = Taylor2<2>;

    /// f at points of the box lies in the model's enclosure, for each function.
    #[test]
    fn each_function_encloses_its_values() {
        let boxes = [
            (0.3, 0.9, -2.0, -1.2),
            (1.4, 1.7, 0.1, 0.2),
            (2.0, 2.0, -0.5, 0.5),
            (-3.0, 3.0, 0.5, 2.5),
        ];
        for (a, b, c, d) in boxes {
            let (x, y) = (Interval::new(a, b), Interval::new(c, d));
            let (tx, ty) = (T::variable(x, 0), T::variable(y, 1));
            for (name, model, exact) in crate::taylor::tests::cases::<T>() {
                let m = model(tx, ty);
                let (e, lin) = (m.bound(), m.linearised().bound());
                for i in 0..=12 {
                    for j in 0..=12 {
                        let (u, v) = (a + (b - a) * i as f64 / 12.0, c + (d - c) * j as f64 / 12.0);
                        let want = exact(u, v);
                        if !want.is_finite() {
                            continue;
                        }
                        assert!(e.contains(want), "{name} at ({u}, {v}): {want} ∉ {e:?}");
                        assert!(lin.contains(want), "{name} linearised: {want} ∉ {lin:?}");
                        // the model at the point itself, not only its bound
                        let t = [
                            if b > a {
                                (2.0 * u - a - b) / (b - a)
                            } else {
                                0.0
                            },
                            if d > c {
                                (2.0 * v - c - d) / (d - c)
                            } else {
                                0.0
                            },
                        ];
                        let at = (0..2).fold(m.c, |s, k| {
                            let q = (k..2)
                                .fold(ZERO, |s, l| s + m.h[k][l] * Interval::point(t[k] * t[l]));
                            s + m.g[k] * Interval::point(t[k]) + q
                        });
                        assert!(
                            at.inflate(1e-12 * (1.0 + want.abs())).contains(want),
                            "{name} at t = {t:?}: {want} ∉ {at:?}"
                        );
                    }
                }
            }
        }
    }

    /// The overestimation falls with the cube of the width: a tenth of the box, a
    /// thousandth of the excess over the true range (the first-order model: a hundredth).
    #[test]
    fn the_excess_shrinks_cubically() {
        let excess = |h: f64| {
            let x = Taylor2::<1>::variable(Interval::new(1.0 - h, 1.0 + h), 0);
            let (s, c) = x.sin_cos();
            let y = (s * c).bound();
            let exact = 0.5 * ((2.0 * (1.0 - h)).sin() - (2.0 * (1.0 + h)).sin()).abs();
            y.width() - exact
        };
        let (wide, narrow) = (excess(0.1), excess(0.01));
        assert!(wide > 0.0 && narrow > 0.0);
        assert!(narrow < wide / 500.0, "{wide:e} → {narrow:e}");
    }

    /// g t + h t² over [−1, 1]: the ends when monotone, the vertex when it lies inside.
    #[test]
    fn a_quadratic_range_holds_its_vertex() {
        let p = Interval::point;
        // 3t + t²: monotone, [−2, 4] exactly (up to rounding)
        let m = quadratic(p(3.0), p(1.0));
        assert!(m.contains(-2.0) && m.contains(4.0) && m.lo > -2.001 && m.hi < 4.001);
        // −0.6 t + t²: vertex t = 0.3, value −0.09, inside
        let v = quadratic(p(-0.6), p(1.0));
        assert!(v.contains(-0.09) && v.contains(1.6) && v.lo > -0.1);
        // h of either sign: the naive bound
        let z = quadratic(p(0.5), Interval::new(-1.0, 1.0));
        assert!(z.contains(-1.5) && z.contains(1.5));
        // a model of (x − 0.3)² over x ∈ [−1, 1] reaches 0
        let x = Taylor2::<1>::variable(Interval::new(-1.0, 1.0), 0);
        let d = x - Taylor2::from_f64(0.3);
        assert!((d * d).bound().contains(0.0));
    }

    #[test]
    fn what_cannot_be_bounded_is_entire() {
        let x = Taylor2::<1>::variable(Interval::new(-1.0, 1.0), 0);
        assert_eq!((Taylor2::from_f64(1.0) / x).bound(), Interval::ENTIRE);
        let ln = x.ln().bound();
        assert!(ln.lo == f64::NEG_INFINITY || ln == Interval::ENTIRE);
    }
}
