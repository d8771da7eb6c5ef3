//! The arena, hash-consing and the simplification rules applied on construction.

use std::collections::HashMap;

/// The first variable index of the joint velocities θ̇ (joint angles are below it).
pub const VELOCITY: u16 = 32;

/// Index of a node in a [`Graph`].
///
/// # Example
/// ```
/// use nullspace_codegen::sym::{Graph, Node};
/// let mut g = Graph::new();
/// let x = g.var(0);
/// assert_eq!(g.node(x), Node::Var(0));
/// assert!(x.0 < g.len() as u32);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// One operation. Commutative operands are stored in increasing [`Id`] order.
///
/// # Example
/// ```
/// use nullspace_codegen::sym::{Graph, Node};
/// let mut g = Graph::new();
/// let (x, y) = (g.var(0), g.var(1));
/// let s = g.add(y, x);
/// // commutative operands are stored in increasing id order
/// assert_eq!(g.node(s), Node::Add(x, y));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, as the bits of an f64 (−0 is stored as +0).
    Const(u64),
    /// Joint variable θ_k.
    Var(u16),
    /// Runtime parameter k (a struct field).
    Param(u16),
    /// a + b.
    Add(Id, Id),
    /// a · b.
    Mul(Id, Id),
    /// −a.
    Neg(Id),
    /// a / b.
    Div(Id, Id),
    /// a^k for a small integer k ≥ 2.
    Powi(Id, i32),
    /// sin a.
    Sin(Id),
    /// cos a.
    Cos(Id),
    /// sqrt a.
    Sqrt(Id),
    /// e^a (criteria only).
    Exp(Id),
    /// ln a (criteria only).
    Ln(Id),
}

/// The expression DAG. Every constructor simplifies, then hash-conses.
///
/// # Example
/// ```
/// use nullspace_codegen::sym::{Graph, Node};
/// let mut g = Graph::new();
/// let x = g.var(0);
/// let (a, b) = (g.sin(x), g.sin(x));
/// assert_eq!(a, b); // hash-consed: one node for sin θ0
/// ```
#[derive(Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// Bit k set: the node depends on θ_k (so ∂/∂θ_k of the others is 0 at once).
    deps: Vec<u64>,
    pub(super) diff_memo: HashMap<(Id, u16), Id>,
}

impl Graph {
    /// An empty graph.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// assert!(Graph::new().is_empty());
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The node behind an id.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::{Graph, Node};
    /// let mut g = Graph::new();
    /// let c = g.constant(2.5);
    /// assert_eq!(g.node(c), Node::Const(2.5f64.to_bits()));
    /// ```
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.0 as usize]
    }

    /// Number of nodes.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// g.mul(x, x);
    /// assert!(g.len() >= 2);
    /// ```
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph is empty.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// g.var(0);
    /// assert!(!g.is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The variables a node depends on, as a bit set.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, z) = (g.var(0), g.var(2));
    /// let e = g.mul(x, z);
    /// assert_eq!(g.deps(e), 0b101);
    /// ```
    pub fn deps(&self, id: Id) -> u64 {
        self.deps[id.0 as usize]
    }

    /// The value of a constant node.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (a, b) = (g.constant(2.0), g.constant(3.0));
    /// let p = g.mul(a, b); // folded
    /// assert_eq!(g.as_const(p), Some(6.0));
    /// ```
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// The id of a node, if the graph has it.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::{Graph, Node};
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let s = g.sin(x);
    /// assert_eq!(g.lookup(Node::Sin(x)), Some(s));
    /// assert_eq!(g.lookup(Node::Cos(x)), None);
    /// ```
    pub fn lookup(&self, node: Node) -> Option<Id> {
        self.index.get(&node).copied()
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let deps = match node {
            Node::Const(_) | Node::Param(_) => 0,
            Node::Var(k) => 1u64 << k,
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => self.deps(a) | self.deps(b),
            Node::Neg(a)
            | Node::Powi(a, _)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Sqrt(a)
            | Node::Exp(a)
            | Node::Ln(a) => self.deps(a),
        };
        let id = Id(u32::try_from(self.nodes.len()).expect("fewer than 2^32 nodes"));
        debug_assert!(
            children(node).iter().all(|c| c.0 < id.0),
            "children precede parents"
        );
        self.nodes.push(node);
        self.deps.push(deps);
        self.index.insert(node, id);
        id
    }

    /// A constant (NaN is kept as is; −0 becomes +0 so equal values share one node).
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// assert_eq!(g.constant(-0.0), g.constant(0.0));
    /// ```
    pub fn constant(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// θ_k; k < 64.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(3);
    /// assert_eq!(g.eval(&[0.0, 0.0, 0.0, 1.5], &[])[x.0 as usize], 1.5);
    /// ```
    pub fn var(&mut self, k: u16) -> Id {
        assert!(k < 64, "at most 64 joint variables");
        self.intern(Node::Var(k))
    }

    /// θ̇_k, the joint velocities of `jacobian_dot`: variable [`VELOCITY`] + k, which
    /// emission reads from `qd` (and the interpreter from `vars[VELOCITY + k]`).
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::{Graph, Node, VELOCITY};
    /// let mut g = Graph::new();
    /// let v = g.velocity(2);
    /// assert_eq!(g.node(v), Node::Var(VELOCITY + 2));
    /// ```
    pub fn velocity(&mut self, k: u16) -> Id {
        self.var(VELOCITY + k)
    }

    /// Runtime parameter k.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let p = g.param(0);
    /// assert_eq!(g.deps(p), 0); // parameters are not differentiated
    /// ```
    pub fn param(&mut self, k: u16) -> Id {
        self.intern(Node::Param(k))
    }

    fn is(&self, id: Id, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// If `id` is c·x with a constant c, returns (c, x); otherwise (1, id).
    fn coefficient(&self, id: Id) -> (f64, Id) {
        if let Node::Mul(a, b) = self.node(id)
            && let Some(c) = self.as_const(a)
        {
            return (c, b);
        }
        (1.0, id)
    }

    /// a + b.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, zero) = (g.var(0), g.constant(0.0));
    /// assert_eq!(g.add(x, zero), x); // x + 0 = x
    /// ```
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.node(a), self.node(b)) {
            // constant folding
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(a).unwrap() + self.as_const(b).unwrap();
                return self.constant(v);
            }
            // 0 + x = x
            _ if self.is(a, 0.0) => return b,
            _ if self.is(b, 0.0) => return a,
            // (−x) + (−y) = −(x + y): keeps negations outermost, where they cancel
            (Node::Neg(x), Node::Neg(y)) => {
                let s = self.add(x, y);
                return self.neg(s);
            }
            // x + (−x) = 0
            (Node::Neg(x), _) if x == b => return self.constant(0.0),
            (_, Node::Neg(y)) if y == a => return self.constant(0.0),
            _ => {}
        }
        // collect terms: c1·x + c2·x = (c1 + c2)·x
        let (ca, xa) = self.coefficient(a);
        let (cb, xb) = self.coefficient(b);
        if xa == xb && self.as_const(xa).is_none() {
            let c = self.constant(ca + cb);
            return self.mul(c, xa);
        }
        // factor a common constant: c·x + c·y = c·(x + y)
        if ca == cb && ca != 1.0 {
            let s = self.add(xa, xb);
            let c = self.constant(ca);
            return self.mul(c, s);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// a − b.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let d = g.sub(x, x);
    /// assert_eq!(g.as_const(d), Some(0.0));
    /// ```
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// −a.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let n = g.neg(x);
    /// assert_eq!(g.neg(n), x); // −(−x) = x
    /// ```
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            // constant folding
            Node::Const(_) => {
                let v = -self.as_const(a).unwrap();
                self.constant(v)
            }
            // −(−x) = x
            Node::Neg(x) => x,
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// a · b.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, one) = (g.var(0), g.constant(1.0));
    /// assert_eq!(g.mul(x, one), x);
    /// ```
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        // constants first: a constant always has the smaller id once it is interned
        // early, but not necessarily; order by "is constant" instead.
        let (a, b) = if self.as_const(b).is_some() && self.as_const(a).is_none() {
            (b, a)
        } else {
            (a, b)
        };
        match (self.node(a), self.node(b)) {
            // constant folding
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(a).unwrap() * self.as_const(b).unwrap();
                self.constant(v)
            }
            // 0·x = 0 (x is finite wherever generated code is defined)
            _ if self.is(a, 0.0) => self.constant(0.0),
            // 1·x = x
            _ if self.is(a, 1.0) => b,
            // (−1)·x = −x
            _ if self.is(a, -1.0) => self.neg(b),
            // (−c)·x = −(c·x): negations outermost
            (Node::Const(_), _) if self.as_const(a).unwrap() < 0.0 => {
                let c = self.constant(-self.as_const(a).unwrap());
                let p = self.mul(c, b);
                self.neg(p)
            }
            // c1·(c2·x) = (c1c2)·x
            (Node::Const(_), Node::Mul(c2, x)) if self.as_const(c2).is_some() => {
                let c = self.constant(self.as_const(a).unwrap() * self.as_const(c2).unwrap());
                self.mul(c, x)
            }
            // (−x)·y = −(x·y)
            (Node::Neg(x), _) => {
                let p = self.mul(x, b);
                self.neg(p)
            }
            (_, Node::Neg(y)) => {
                let p = self.mul(a, y);
                self.neg(p)
            }
            // x·x = x²
            _ if a == b => self.powi(a, 2),
            _ => self.intern(Node::Mul(a, b)),
        }
    }

    /// a / b.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, y) = (g.var(0), g.var(1));
    /// let q = g.div(x, y);
    /// assert_eq!(g.eval(&[3.0, 2.0], &[])[q.0 as usize], 1.5);
    /// ```
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.node(a), self.node(b)) {
            // constant folding
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(a).unwrap() / self.as_const(b).unwrap();
                self.constant(v)
            }
            // x / 1 = x
            _ if self.is(b, 1.0) => a,
            // 0 / x = 0
            _ if self.is(a, 0.0) => a,
            // (−x)/y = −(x/y), x/(−y) = −(x/y)
            (Node::Neg(x), _) => {
                let q = self.div(x, b);
                self.neg(q)
            }
            (_, Node::Neg(y)) => {
                let q = self.div(a, y);
                self.neg(q)
            }
            // x / c = (1/c)·x when 1/c is exact (c a power of two)
            (_, Node::Const(_)) if is_power_of_two(self.as_const(b).unwrap()) => {
                let c = self.constant(1.0 / self.as_const(b).unwrap());
                self.mul(c, a)
            }
            _ => self.intern(Node::Div(a, b)),
        }
    }

    /// a^k.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let c = g.powi(x, 3);
    /// assert_eq!(g.eval(&[2.0], &[])[c.0 as usize], 8.0);
    /// ```
    pub fn powi(&mut self, a: Id, k: i32) -> Id {
        match (self.node(a), k) {
            (_, 0) => self.constant(1.0),
            (_, 1) => a,
            (Node::Const(_), _) => {
                let v = self.as_const(a).unwrap().powi(k);
                self.constant(v)
            }
            // (−x)^k = ±x^k
            (Node::Neg(x), _) => {
                let p = self.powi(x, k);
                if k % 2 == 0 { p } else { self.neg(p) }
            }
            _ => self.intern(Node::Powi(a, k)),
        }
    }

    /// sin a.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let zero = g.constant(0.0);
    /// let s = g.sin(zero);
    /// assert_eq!(g.as_const(s), Some(0.0)); // folded
    /// ```
    pub fn sin(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = self.as_const(a).unwrap().sin();
                self.constant(v)
            }
            // sin(−x) = −sin x
            Node::Neg(x) => {
                let s = self.sin(x);
                self.neg(s)
            }
            _ => self.intern(Node::Sin(a)),
        }
    }

    /// cos a.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let c = g.cos(x);
    /// assert_eq!(g.eval(&[0.0], &[])[c.0 as usize], 1.0);
    /// ```
    pub fn cos(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = self.as_const(a).unwrap().cos();
                self.constant(v)
            }
            // cos(−x) = cos x
            Node::Neg(x) => self.cos(x),
            _ => self.intern(Node::Cos(a)),
        }
    }

    /// sqrt a.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let r = g.sqrt(x);
    /// assert_eq!(g.eval(&[9.0], &[])[r.0 as usize], 3.0);
    /// ```
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = self.as_const(a).unwrap().sqrt();
                self.constant(v)
            }
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// eᵃ.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let e = g.exp(x);
    /// let l = g.ln(e);
    /// assert_eq!(g.eval(&[0.0], &[])[e.0 as usize], 1.0);
    /// assert_eq!(g.eval(&[2.0], &[])[l.0 as usize], 2.0);
    /// ```
    pub fn exp(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = self.as_const(a).unwrap().exp();
                self.constant(v)
            }
            _ => self.intern(Node::Exp(a)),
        }
    }

    /// ln a.
    pub fn ln(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(_) => {
                let v = self.as_const(a).unwrap().ln();
                self.constant(v)
            }
            _ => self.intern(Node::Ln(a)),
        }
    }

    /// Σ of the terms (0 for none).
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let terms: Vec<_> = (0..3).map(|k| g.var(k)).collect();
    /// let s = g.sum(terms);
    /// assert_eq!(g.eval(&[1.0, 2.0, 3.0], &[])[s.0 as usize], 6.0);
    /// ```
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let zero = self.constant(0.0);
        terms.into_iter().fold(zero, |acc, t| self.add(acc, t))
    }
}

fn is_power_of_two(c: f64) -> bool {
    c != 0.0 && c.is_finite() && {
        let (m, _) = frexp(c.abs());
        m == 0.5
    }
}

/// Mantissa in [0.5, 1) and exponent, for finite nonzero x.
fn frexp(x: f64) -> (f64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    if exp == 0 {
        let (m, e) = frexp(x * 2f64.powi(64));
        return (m, e - 64);
    }
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, exp - 1022)
}

/// The children of a node.
///
/// # Example
/// ```
/// use nullspace_codegen::sym::{Graph, children};
/// let mut g = Graph::new();
/// let (x, y) = (g.var(0), g.var(1));
/// let p = g.mul(x, y);
/// assert_eq!(children(g.node(p)), vec![x, y]);
/// ```
pub fn children(node: Node) -> Vec<Id> {
    match node {
        Node::Const(_) | Node::Var(_) | Node::Param(_) => vec![],
        Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
        Node::Neg(a)
        | Node::Powi(a, _)
        | Node::Sin(a)
        | Node::Cos(a)
        | Node::Sqrt(a)
        | Node::Exp(a)
        | Node::Ln(a) => vec![a],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_expressions_share_one_node() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let a = g.add(x, y);
        let b = g.add(y, x);
        assert_eq!(a, b);
        let s1 = g.sin(a);
        let s2 = g.sin(b);
        assert_eq!(s1, s2);
    }

    #[test]
    fn rules_fold_and_cancel() {
        let mut g = Graph::new();
        let x = g.var(0);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let five = g.add(two, three);
        assert_eq!(g.as_const(five), Some(5.0));
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.add(x, nx), g.constant(0.0));
        let tx = g.mul(two, x);
        let thx = g.mul(three, x);
        let fx = g.mul(five, x);
        assert_eq!(g.add(tx, thx), fx);
        let m = g.mul(nx, nx);
        let sq = g.powi(x, 2);
        assert_eq!(m, sq);
        let half = g.div(x, two);
        assert_eq!(g.node(half), Node::Mul(g.constant(0.5), x));
        let third = g.div(x, three);
        assert!(matches!(g.node(third), Node::Div(..)));
    }

    #[test]
    fn powers_of_two_are_recognised() {
        assert!(is_power_of_two(0.25) && is_power_of_two(-8.0) && is_power_of_two(1.0));
        assert!(!is_power_of_two(3.0) && !is_power_of_two(0.0) && !is_power_of_two(f64::INFINITY));
        assert!(is_power_of_two(f64::MIN_POSITIVE / 4.0));
    }
}
