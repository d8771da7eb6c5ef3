//! The interpreter: evaluates every node of a graph numerically, in arena order,
//! in f64 or in any other number type (double-double for accuracy studies, say).

use std::ops::{Add, Div, Mul, Neg};

use super::graph::{Graph, Node};

/// The arithmetic the interpreter needs from a number type.
pub trait Real:
    Copy + Add<Output = Self> + Mul<Output = Self> + Neg<Output = Self> + Div<Output = Self>
{
    /// The constant c.
    fn from_f64(c: f64) -> Self;
    /// x^k.
    fn powi(self, k: i32) -> Self;
    /// sin x.
    fn sin(self) -> Self;
    /// cos x.
    fn cos(self) -> Self;
    /// sqrt x.
    fn sqrt(self) -> Self;
}

impl Real for f64 {
    fn from_f64(c: f64) -> Self {
        c
    }
    fn powi(self, k: i32) -> Self {
        f64::powi(self, k)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Graph {
    /// The value of every node for joint values `vars` and parameters `params`.
    ///
    /// One forward pass suffices because children precede parents.
    pub fn eval(&self, vars: &[f64], params: &[f64]) -> Vec<f64> {
        self.eval_in(vars, params)
    }

    /// [`Graph::eval`] in any [`Real`] number type.
    pub fn eval_in<T: Real>(&self, vars: &[T], params: &[T]) -> Vec<T> {
        let mut v: Vec<T> = Vec::with_capacity(self.len());
        for i in 0..self.len() {
            let at = |id: super::Id| v[id.0 as usize];
            let x = match self.node(super::Id(i as u32)) {
                Node::Const(bits) => T::from_f64(f64::from_bits(bits)),
                Node::Var(k) => vars[k as usize],
                Node::Param(k) => params[k as usize],
                Node::Add(a, b) => at(a) + at(b),
                Node::Mul(a, b) => at(a) * at(b),
                Node::Neg(a) => -at(a),
                Node::Div(a, b) => at(a) / at(b),
                Node::Powi(a, k) => at(a).powi(k),
                Node::Sin(a) => at(a).sin(),
                Node::Cos(a) => at(a).cos(),
                Node::Sqrt(a) => at(a).sqrt(),
            };
            v.push(x);
        }
        v
    }
}
