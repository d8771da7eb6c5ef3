//! Symbolic differentiation: one named rule per node kind, memoised per (node, variable).

use super::graph::{Graph, Id, Node};

impl Graph {
    /// ∂e/∂θ_k, simplified and hash-consed like everything else.
    ///
    /// Nodes that do not depend on θ_k differentiate to 0 at once (from the
    /// dependency bit sets), which keeps the work proportional to what changes.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let s = g.sin(x);
    /// let e = g.mul(x, s); // x sin x
    /// let d = g.diff(e, 0); // sin x + x cos x
    /// let v = g.eval(&[1.0], &[]);
    /// assert!((v[d.0 as usize] - (1f64.sin() + 1f64.cos())).abs() < 1e-15);
    /// ```
    pub fn diff(&mut self, e: Id, k: u16) -> Id {
        if self.deps(e) & (1u64 << k) == 0 {
            return self.constant(0.0);
        }
        if let Some(&d) = self.diff_memo.get(&(e, k)) {
            return d;
        }
        let d = match self.node(e) {
            // leaves: only θ_k itself survives the dependency test above
            Node::Const(_) | Node::Param(_) | Node::Var(_) => self.constant(1.0),
            // sum rule
            Node::Add(a, b) => {
                let (da, db) = (self.diff(a, k), self.diff(b, k));
                self.add(da, db)
            }
            // product rule
            Node::Mul(a, b) => {
                let (da, db) = (self.diff(a, k), self.diff(b, k));
                let l = self.mul(da, b);
                let r = self.mul(a, db);
                self.add(l, r)
            }
            // −a
            Node::Neg(a) => {
                let da = self.diff(a, k);
                self.neg(da)
            }
            // quotient rule in the form (da − q·db)/b, which reuses q = a/b
            Node::Div(a, b) => {
                let (da, db) = (self.diff(a, k), self.diff(b, k));
                let qdb = self.mul(e, db);
                let num = self.sub(da, qdb);
                self.div(num, b)
            }
            // power rule: n·a^(n−1)·da
            Node::Powi(a, n) => {
                let da = self.diff(a, k);
                let p = self.powi(a, n - 1);
                let c = self.constant(f64::from(n));
                let cp = self.mul(c, p);
                self.mul(cp, da)
            }
            // sin' = cos
            Node::Sin(a) => {
                let da = self.diff(a, k);
                let c = self.cos(a);
                self.mul(c, da)
            }
            // cos' = −sin
            Node::Cos(a) => {
                let da = self.diff(a, k);
                let s = self.sin(a);
                let p = self.mul(s, da);
                self.neg(p)
            }
            // sqrt' = 1/(2 sqrt), reusing the node itself
            Node::Sqrt(a) => {
                let da = self.diff(a, k);
                let two = self.constant(2.0);
                let den = self.mul(two, e);
                self.div(da, den)
            }
            // exp' = exp, reusing the node itself
            Node::Exp(a) => {
                let da = self.diff(a, k);
                self.mul(e, da)
            }
            // ln' = 1/a
            Node::Ln(a) => {
                let da = self.diff(a, k);
                self.div(da, a)
            }
        };
        self.diff_memo.insert((e, k), d);
        d
    }
}

#[cfg(test)]
mod tests {
    use super::super::Graph;

    #[test]
    fn derivatives_match_finite_differences() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let p = g.param(0);
        // e = sqrt(x² y + p) · sin(x + y) / (1 + cos y)³
        let x2 = g.powi(x, 2);
        let x2y = g.mul(x2, y);
        let inner = g.add(x2y, p);
        let r = g.sqrt(inner);
        let s = g.add(x, y);
        let sn = g.sin(s);
        let num = g.mul(r, sn);
        let one = g.constant(1.0);
        let cy = g.cos(y);
        let den0 = g.add(one, cy);
        let den = g.powi(den0, 3);
        let e = g.div(num, den);
        let dx = g.diff(e, 0);
        let dy = g.diff(e, 1);
        let dxy = g.diff(dx, 1);
        let at = |g: &Graph, id: super::super::Id, v: [f64; 2]| g.eval(&v, &[0.7])[id.0 as usize];
        let v = [0.4, 1.1];
        let h = 1e-5;
        let fd = |id: super::super::Id, k: usize, v: [f64; 2]| {
            let (mut a, mut b) = (v, v);
            a[k] += h;
            b[k] -= h;
            (at(&g, id, a) - at(&g, id, b)) / (2.0 * h)
        };
        assert!((at(&g, dx, v) - fd(e, 0, v)).abs() < 1e-8);
        assert!((at(&g, dy, v) - fd(e, 1, v)).abs() < 1e-8);
        assert!((at(&g, dxy, v) - fd(dx, 1, v)).abs() < 1e-7);
        // a node independent of θ_1 differentiates to the shared zero.
        assert_eq!(g.diff(x2, 1), g.constant(0.0));
    }
}
