//! The criterion H(θ) that optimality-based redundancy resolution maximises (Eq. 5):
//! a built-in [`Measure`] or an expression over measures, joint coordinates and the
//! arm's parameters. The derive and the TOML reader build one; the codegen turns it
//! into expressions with their derivatives, the num-dual reference interprets it.

use alloc::boxed::Box;
use core::fmt;

use crate::{BinOp, DhError, Function, Measure, Op, check_limits};

/// A criterion H(θ) to maximise: an expression tree.
///
/// `Param(k)` is the k-th runtime parameter of a derived arm (a struct field); the
/// runtime reference takes criteria with every parameter replaced by its value
/// ([`Criterion::bind`]).
///
/// # Example
/// ```
/// use nullspace_core::{Criterion, Measure};
/// // manipulability − 0.1·q[1]²
/// let c = Criterion::Measure(Measure::Manipulability)
///     - Criterion::Const(0.1) * Criterion::Joint(1).powi(2);
/// assert_eq!(c.to_string(), "manipulability - 0.1 * q[1].powi(2)");
/// assert!(c.uses(Measure::Manipulability) && !c.uses(Measure::JointLimits));
/// assert_eq!(Criterion::default(), Criterion::Measure(Measure::Manipulability));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Criterion {
    /// A number.
    Const(f64),
    /// θᵢ, joint coordinate `i` (base = 0).
    Joint(usize),
    /// A runtime parameter of a derived arm, by index.
    Param(usize),
    /// A built-in measure.
    Measure(Measure),
    /// −a.
    Neg(Box<Criterion>),
    /// a ∘ b.
    Binary(BinOp, Box<Criterion>, Box<Criterion>),
    /// aᵏ.
    Powi(Box<Criterion>, i32),
    /// f(a).
    Call(Function, Box<Criterion>),
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion::Measure(Measure::Manipulability)
    }
}

impl Criterion {
    /// aᵏ.
    pub fn powi(self, k: i32) -> Criterion {
        Criterion::Powi(Box::new(self), k)
    }

    /// f(a).
    pub fn call(self, f: Function) -> Criterion {
        Criterion::Call(f, Box::new(self))
    }

    /// Whether the expression names measure `m`.
    pub fn uses(&self, m: Measure) -> bool {
        let mut found = false;
        self.visit(&mut |c| found |= *c == Criterion::Measure(m));
        found
    }

    /// Whether it is the default, manipulability alone.
    pub fn is_default(&self) -> bool {
        *self == Criterion::default()
    }

    /// Calls `f` on every node, parents first.
    pub fn visit(&self, f: &mut impl FnMut(&Criterion)) {
        f(self);
        match self {
            Criterion::Neg(a) | Criterion::Powi(a, _) | Criterion::Call(_, a) => a.visit(f),
            Criterion::Binary(_, a, b) => {
                a.visit(f);
                b.visit(f);
            }
            Criterion::Const(_)
            | Criterion::Joint(_)
            | Criterion::Param(_)
            | Criterion::Measure(_) => {}
        }
    }

    /// The criterion with every `Param(k)` replaced by `values[k]`.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Criterion;
    /// let c = Criterion::Param(0) * Criterion::Joint(2);
    /// assert_eq!(c.bind(&[0.5]), Criterion::Const(0.5) * Criterion::Joint(2));
    /// ```
    pub fn bind(&self, values: &[f64]) -> Criterion {
        let b = |a: &Criterion| Box::new(a.bind(values));
        match self {
            Criterion::Param(k) => Criterion::Const(values.get(*k).copied().unwrap_or(f64::NAN)),
            Criterion::Const(_) | Criterion::Joint(_) | Criterion::Measure(_) => self.clone(),
            Criterion::Neg(a) => Criterion::Neg(b(a)),
            Criterion::Binary(op, x, y) => Criterion::Binary(*op, b(x), b(y)),
            Criterion::Powi(a, k) => Criterion::Powi(b(a), *k),
            Criterion::Call(f, a) => Criterion::Call(*f, b(a)),
        }
    }

    /// The rules a criterion must satisfy on an arm of `n` joints with the given
    /// limits and `params` parameters: joints and parameters in range, constants
    /// finite, limits where a measure reads them.
    ///
    /// # Errors
    /// The first [`DhError`] found.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::{Criterion, DhError, Measure};
    /// let c = Criterion::Measure(Measure::JointLimits);
    /// assert_eq!(c.check(3, &[None; 3], 0), Err(DhError::NoLimits { measure: Measure::JointLimits }));
    /// assert_eq!(c.check(3, &[None, Some((-1.0, 1.0)), None], 0), Ok(()));
    /// assert_eq!(Criterion::Joint(3).check(3, &[], 0), Err(DhError::CriterionJoint { joint: 3, joints: 3 }));
    /// ```
    pub fn check(
        &self,
        n: usize,
        limits: &[Option<(f64, f64)>],
        params: usize,
    ) -> Result<(), DhError> {
        check_limits(limits)?;
        let mut err = None;
        self.visit(&mut |c| {
            let e = match *c {
                Criterion::Joint(i) if i >= n => Some(DhError::CriterionJoint {
                    joint: i,
                    joints: n,
                }),
                Criterion::Param(k) if k >= params => Some(DhError::CriterionParam { index: k }),
                Criterion::Const(v) if !v.is_finite() => {
                    Some(DhError::CriterionConstant { value: v })
                }
                Criterion::Measure(m) if m.needs_limits() && limits.iter().all(Option::is_none) => {
                    Some(DhError::NoLimits { measure: m })
                }
                _ => None,
            };
            if err.is_none() {
                err = e;
            }
        });
        err.map_or(Ok(()), Err)
    }
}

macro_rules! binary {
    ($($tr:ident $method:ident $op:ident),*) => {$(
        impl core::ops::$tr for Criterion {
            type Output = Criterion;
            fn $method(self, rhs: Criterion) -> Criterion {
                Criterion::Binary(BinOp::$op, Box::new(self), Box::new(rhs))
            }
        }
    )*};
}
binary!(Add add Add, Sub sub Sub, Mul mul Mul, Div div Div);

impl core::ops::Neg for Criterion {
    type Output = Criterion;
    fn neg(self) -> Criterion {
        Criterion::Neg(Box::new(self))
    }
}

impl Criterion {
    /// Binding strength, for printing with the parentheses Rust needs.
    fn precedence(&self) -> u8 {
        match self {
            Criterion::Binary(BinOp::Add | BinOp::Sub, ..) => 1,
            Criterion::Binary(BinOp::Mul | BinOp::Div, ..) => 2,
            Criterion::Neg(_) => 3,
            Criterion::Const(v) if *v < 0.0 => 3,
            _ => 4,
        }
    }
}

/// The expression in the Rust syntax the derive and the TOML key accept; parameters
/// print as `p0`, `p1`, … ([`Criterion::with_names`] prints their names).
impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write(f, self, &[] as &[&str])
    }
}

/// A [`Criterion`] printed with its parameters' names ([`Criterion::with_names`]).
#[derive(Clone, Copy, Debug)]
pub struct WithNames<'a, S> {
    criterion: &'a Criterion,
    names: &'a [S],
}

impl<S: AsRef<str>> fmt::Display for WithNames<'_, S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write(f, self.criterion, self.names)
    }
}

impl Criterion {
    /// The expression as the user wrote it: `Param(k)` printed as `names[k]` (as `pk`
    /// where `names` has no k-th entry).
    ///
    /// # Example
    /// ```
    /// use nullspace_core::{Criterion, Measure};
    /// let c = Criterion::Measure(Measure::Manipulability) - Criterion::Param(0) * Criterion::Joint(1).powi(2);
    /// assert_eq!(c.to_string(), "manipulability - p0 * q[1].powi(2)");
    /// assert_eq!(c.with_names(&["w"]).to_string(), "manipulability - w * q[1].powi(2)");
    /// ```
    pub fn with_names<'a, S: AsRef<str>>(&'a self, names: &'a [S]) -> WithNames<'a, S> {
        WithNames {
            criterion: self,
            names,
        }
    }
}

/// The one printer behind both: recursive, as the tree's depth is bounded
/// (the code generator's `check_size` refuses deep input before a tree is built).
fn write<S: AsRef<str>>(f: &mut fmt::Formatter<'_>, c: &Criterion, names: &[S]) -> fmt::Result {
    let wrap = |f: &mut fmt::Formatter<'_>, c: &Criterion, min: u8| {
        if c.precedence() < min {
            f.write_str("(")?;
            write(f, c, names)?;
            f.write_str(")")
        } else {
            write(f, c, names)
        }
    };
    match c {
        // Debug keeps the point: 2.0, not 2
        Criterion::Const(v) => write!(f, "{v:?}"),
        Criterion::Joint(i) => write!(f, "q[{i}]"),
        Criterion::Param(k) => match names.get(*k) {
            Some(name) => f.write_str(name.as_ref()),
            None => write!(f, "p{k}"),
        },
        Criterion::Measure(m) => f.write_str(m.name()),
        Criterion::Neg(a) => {
            f.write_str("-")?;
            wrap(f, a, 3)
        }
        Criterion::Binary(op, a, b) => {
            let (sym, p) = match op {
                BinOp::Add => ("+", 1),
                BinOp::Sub => ("-", 1),
                BinOp::Mul => ("*", 2),
                BinOp::Div => ("/", 2),
            };
            wrap(f, a, p)?;
            write!(f, " {sym} ")?;
            // a − (b + c), a / (b · c): the right operand binds tighter
            wrap(f, b, p + 1)
        }
        Criterion::Powi(a, k) => {
            wrap(f, a, 4)?;
            write!(f, ".powi({k})")
        }
        Criterion::Call(func, a) => {
            wrap(f, a, 4)?;
            write!(f, ".{}()", func.name())
        }
    }
}

impl Criterion {
    /// The expression as postfix steps.
    pub fn postfix(&self) -> alloc::vec::Vec<Op> {
        let mut out = alloc::vec::Vec::new();
        self.push_postfix(&mut out);
        out
    }

    fn push_postfix(&self, out: &mut alloc::vec::Vec<Op>) {
        match self {
            Criterion::Const(v) => out.push(Op::Const(*v)),
            Criterion::Joint(i) => out.push(Op::Joint(*i)),
            Criterion::Param(k) => out.push(Op::Param(*k)),
            Criterion::Measure(m) => out.push(Op::Measure(*m)),
            Criterion::Neg(a) => {
                a.push_postfix(out);
                out.push(Op::Neg);
            }
            Criterion::Binary(op, a, b) => {
                a.push_postfix(out);
                b.push_postfix(out);
                out.push(Op::Binary(*op));
            }
            Criterion::Powi(a, k) => {
                a.push_postfix(out);
                out.push(Op::Powi(*k));
            }
            Criterion::Call(f, a) => {
                a.push_postfix(out);
                out.push(Op::Call(*f));
            }
        }
    }

    /// The expression back from postfix steps; `None` unless they leave exactly one value.
    pub fn from_postfix(ops: &[Op]) -> Option<Criterion> {
        let mut stack: alloc::vec::Vec<Criterion> = alloc::vec::Vec::new();
        for op in ops {
            let c = match *op {
                Op::Const(v) => Criterion::Const(v),
                Op::Joint(i) => Criterion::Joint(i),
                Op::Param(k) => Criterion::Param(k),
                Op::Measure(m) => Criterion::Measure(m),
                Op::Neg => -stack.pop()?,
                Op::Powi(k) => stack.pop()?.powi(k),
                Op::Call(f) => stack.pop()?.call(f),
                Op::Binary(op) => {
                    let b = stack.pop()?;
                    let a = stack.pop()?;
                    Criterion::Binary(op, Box::new(a), Box::new(b))
                }
            };
            stack.push(c);
        }
        (stack.len() == 1).then(|| stack.pop()).flatten()
    }
}
