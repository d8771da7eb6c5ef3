//! The interpreter: evaluates every node of a graph numerically, in arena order,
//! in f64 or in any other number type (double-double for accuracy studies, say).

use std::ops::{Add, Div, Mul, Neg};

use super::graph::{Graph, Id, Node};

/// The arithmetic the interpreter needs from a number type.
///
/// # Example
/// ```
/// use nullspace_codegen::sym::{Graph, Real};
/// #[derive(Clone, Copy)]
/// struct Interval(f64, f64); // a toy number type: bounds of a value
/// impl std::ops::Add for Interval { type Output = Self; fn add(self, o: Self) -> Self { Interval(self.0 + o.0, self.1 + o.1) } }
/// impl std::ops::Mul for Interval { type Output = Self; fn mul(self, o: Self) -> Self {
///     let p = [self.0 * o.0, self.0 * o.1, self.1 * o.0, self.1 * o.1];
///     Interval(p.iter().copied().fold(f64::MAX, f64::min), p.iter().copied().fold(f64::MIN, f64::max)) } }
/// impl std::ops::Neg for Interval { type Output = Self; fn neg(self) -> Self { Interval(-self.1, -self.0) } }
/// impl std::ops::Div for Interval { type Output = Self; fn div(self, o: Self) -> Self { self * Interval(1.0 / o.1, 1.0 / o.0) } }
/// impl Real for Interval {
///     fn from_f64(c: f64) -> Self { Interval(c, c) }
///     fn powi(self, k: i32) -> Self { (1..k).fold(self, |a, _| a * self) }
///     fn sin(self) -> Self { Interval(-1.0, 1.0) }
///     fn cos(self) -> Self { Interval(-1.0, 1.0) }
///     fn sqrt(self) -> Self { Interval(self.0.sqrt(), self.1.sqrt()) }
/// }
/// let mut g = Graph::new();
/// let (x, two) = (g.var(0), g.constant(2.0));
/// let e = g.mul(x, two);
/// let v = g.eval_in(&[Interval(1.0, 2.0)], &[]);
/// let r = v[e.0 as usize];
/// assert_eq!((r.0, r.1), (2.0, 4.0));
/// ```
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
    /// eˣ; NaN unless the type has it (only criteria use it).
    fn exp(self) -> Self {
        Self::from_f64(f64::NAN)
    }
    /// ln x; NaN unless the type has it (only criteria use it).
    fn ln(self) -> Self {
        Self::from_f64(f64::NAN)
    }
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
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
}

impl Graph {
    /// The value of every node for joint values `vars` and parameters `params`.
    ///
    /// One forward pass suffices because children precede parents.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, p) = (g.var(0), g.param(0));
    /// let e = g.mul(x, p);
    /// assert_eq!(g.eval(&[3.0], &[0.5])[e.0 as usize], 1.5);
    /// ```
    pub fn eval(&self, vars: &[f64], params: &[f64]) -> Vec<f64> {
        self.eval_in(vars, params)
    }

    /// [`Graph::eval`] in any [`Real`] number type.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let e = g.powi(x, 2);
    /// // f32 is not a `Real` here; f64 is, and so is any type implementing the trait.
    /// assert_eq!(g.eval_in::<f64>(&[3.0], &[])[e.0 as usize], 9.0);
    /// ```
    pub fn eval_in<T: Real>(&self, vars: &[T], params: &[T]) -> Vec<T> {
        let mut v: Vec<T> = Vec::with_capacity(self.len());
        for i in 0..self.len() {
            let x = self.value(Id(i as u32), &v, vars, params);
            v.push(x);
        }
        v
    }

    /// The nodes `roots` depend on, themselves included, in arena order (children
    /// first): what [`Graph::eval_plan`] must compute for them.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let (x, y) = (g.var(0), g.var(1));
    /// let s = g.sin(x);
    /// let _unused = g.cos(y);
    /// assert_eq!(g.plan(&[s]), vec![x, s]);
    /// ```
    pub fn plan(&self, roots: &[Id]) -> Vec<Id> {
        let mut needed = vec![false; self.len()];
        let mut stack = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !std::mem::replace(&mut needed[id.0 as usize], true) {
                stack.extend(super::children(self.node(id)));
            }
        }
        (0..self.len() as u32)
            .map(Id)
            .filter(|id| needed[id.0 as usize])
            .collect()
    }

    /// Evaluates the nodes of `plan` (from [`Graph::plan`]) into `values`, indexed by
    /// id and as long as the graph; entries outside the plan are left as they are.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::sym::Graph;
    /// let mut g = Graph::new();
    /// let x = g.var(0);
    /// let e = g.powi(x, 2);
    /// let mut values = vec![f64::NAN; g.len()];
    /// g.eval_plan(&g.plan(&[e]), &[3.0], &[], &mut values);
    /// assert_eq!(values[e.0 as usize], 9.0);
    /// ```
    pub fn eval_plan<T: Real>(&self, plan: &[Id], vars: &[T], params: &[T], values: &mut [T]) {
        for &id in plan {
            values[id.0 as usize] = self.value(id, values, vars, params);
        }
    }

    /// One node's value from its children's in `v`.
    fn value<T: Real>(&self, id: Id, v: &[T], vars: &[T], params: &[T]) -> T {
        let at = |c: Id| v[c.0 as usize];
        match self.node(id) {
            Node::Const(bits) => T::from_f64(f64::from_bits(bits)),
            // a variable past `vars` (the velocities θ̇, unless given) is NaN, so that
            // what depends on it cannot pass for a value
            Node::Var(k) => vars
                .get(k as usize)
                .copied()
                .unwrap_or(T::from_f64(f64::NAN)),
            Node::Param(k) => params[k as usize],
            Node::Add(a, b) => at(a) + at(b),
            Node::Mul(a, b) => at(a) * at(b),
            Node::Neg(a) => -at(a),
            Node::Div(a, b) => at(a) / at(b),
            Node::Powi(a, k) => at(a).powi(k),
            Node::Sin(a) => at(a).sin(),
            Node::Cos(a) => at(a).cos(),
            Node::Sqrt(a) => at(a).sqrt(),
            Node::Exp(a) => at(a).exp(),
            Node::Ln(a) => at(a).ln(),
        }
    }
}
