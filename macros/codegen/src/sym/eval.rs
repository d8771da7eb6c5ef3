//! The interpreter: evaluates every node of a graph numerically, in arena order.

use super::graph::{Graph, Node};

impl Graph {
    /// The value of every node for joint values `vars` and parameters `params`.
    ///
    /// One forward pass suffices because children precede parents.
    pub fn eval(&self, vars: &[f64], params: &[f64]) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(self.len());
        for i in 0..self.len() {
            let at = |id: super::Id| v[id.0 as usize];
            let x = match self.node(super::Id(i as u32)) {
                Node::Const(bits) => f64::from_bits(bits),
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
