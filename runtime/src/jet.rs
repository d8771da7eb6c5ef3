//! First-order forward-mode derivatives over any [`Real`]: a value with its gradient
//! in K directions. Over [`Interval`](crate::Interval) it encloses a function and its
//! Jacobian over a box at once, which the Krawczyk operator needs; num-dual's types
//! need a float inner type, which an interval is not.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Real;

/// A value and its K partial derivatives.
///
/// # Example
/// ```
/// use nullspace_runtime::{Jet, Real};
/// // d/dx of x sin x at x = 2, in f64
/// let x = Jet::<f64, 1>::variable(2.0, 0);
/// let y = x * x.sin();
/// assert!((y.d[0] - (2.0f64.sin() + 2.0 * 2.0f64.cos())).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<T, const K: usize> {
    /// The value.
    pub v: T,
    /// ∂/∂x_k, k < K.
    pub d: [T; K],
}

impl<T: Real, const K: usize> Jet<T, K> {
    /// A constant: every derivative zero.
    pub fn constant(v: T) -> Self {
        Jet {
            v,
            d: [T::from_f64(0.0); K],
        }
    }

    /// The variable x_k at value v: ∂/∂x_k = 1.
    pub fn variable(v: T, k: usize) -> Self {
        let mut j = Self::constant(v);
        if k < K {
            j.d[k] = T::from_f64(1.0);
        }
        j
    }

    /// f(v) with f′(v) = `slope`: the chain rule.
    fn chain(self, v: T, slope: T) -> Self {
        Jet {
            v,
            d: self.d.map(|d| slope * d),
        }
    }
}

impl<T: Real, const K: usize> Add for Jet<T, K> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Jet {
            v: self.v + o.v,
            d: core::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}

impl<T: Real, const K: usize> Sub for Jet<T, K> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Jet {
            v: self.v - o.v,
            d: core::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}

impl<T: Real, const K: usize> Neg for Jet<T, K> {
    type Output = Self;
    fn neg(self) -> Self {
        Jet {
            v: -self.v,
            d: self.d.map(|d| -d),
        }
    }
}

impl<T: Real, const K: usize> Mul for Jet<T, K> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule adds
    fn mul(self, o: Self) -> Self {
        Jet {
            v: self.v * o.v,
            d: core::array::from_fn(|k| self.v * o.d[k] + o.v * self.d[k]),
        }
    }
}

impl<T: Real, const K: usize> Div for Jet<T, K> {
    type Output = Self;
    /// (a/b)′ = (a′ − (a/b) b′)/b.
    #[allow(clippy::suspicious_arithmetic_impl)] // the quotient rule subtracts and multiplies
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Jet {
            v: q,
            d: core::array::from_fn(|k| (self.d[k] - q * o.d[k]) / o.v),
        }
    }
}

impl<T: Real, const K: usize> Real for Jet<T, K> {
    fn from_f64(c: f64) -> Self {
        Self::constant(T::from_f64(c))
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, T::from_f64(0.5) / r)
    }
    fn powi(self, k: i32) -> Self {
        match k {
            0 => Self::from_f64(1.0),
            _ => {
                let slope = T::from_f64(f64::from(k)) * self.v.powi(k - 1);
                self.chain(self.v.powi(k), slope)
            }
        }
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.chain(e, e)
    }
    fn ln(self) -> Self {
        self.chain(self.v.ln(), T::from_f64(1.0) / self.v)
    }
}
