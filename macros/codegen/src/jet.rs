//! The criterion H(θ) (Eq. 5) with its gradient and Hessian as expressions: a
//! second-order jet per node of the criterion's tree, combined by the chain rule, so
//! that a measure keeps its own formulation (the manipulability its O(n²) one from
//! `chain.rs`) inside any expression.

use crate::matrix::{squared_minors, symmetric};
use crate::spec::{BinOp, Criterion, Function, Measure};
use crate::sym::{Graph, Id};

/// A value with its gradient and (symmetric) Hessian over the n joint variables.
#[derive(Clone, Debug)]
pub struct Jet {
    /// The value.
    pub value: Id,
    /// ∂/∂θ (n).
    pub gradient: Vec<Id>,
    /// ∂²/∂θ² (n × n).
    pub hessian: Vec<Vec<Id>>,
}

impl Jet {
    /// A value with its derivatives from symbolic differentiation.
    fn differentiate(g: &mut Graph, value: Id, n: usize) -> Jet {
        let gradient: Vec<Id> = (0..n).map(|k| g.diff(value, k as u16)).collect();
        let hessian = symmetric(n, |k, l| g.diff(gradient[k], l as u16));
        Jet {
            value,
            gradient,
            hessian,
        }
    }

    /// φ(u) from φ(u), φ′(u), φ″(u): ∇φ = φ′∇u, ∇²φ = φ′∇²u + φ″∇u∇uᵀ.
    fn chain(g: &mut Graph, u: &Jet, value: Id, d1: Id, d2: Id) -> Jet {
        let n = u.gradient.len();
        let gradient = u.gradient.iter().map(|&d| g.mul(d1, d)).collect();
        let hessian = symmetric(n, |k, l| {
            let a = g.mul(d1, u.hessian[k][l]);
            let p = g.mul(u.gradient[k], u.gradient[l]);
            let b = g.mul(d2, p);
            g.add(a, b)
        });
        Jet {
            value,
            gradient,
            hessian,
        }
    }

    fn add(g: &mut Graph, a: &Jet, b: &Jet) -> Jet {
        let n = a.gradient.len();
        Jet {
            value: g.add(a.value, b.value),
            gradient: (0..n)
                .map(|k| g.add(a.gradient[k], b.gradient[k]))
                .collect(),
            hessian: symmetric(n, |k, l| g.add(a.hessian[k][l], b.hessian[k][l])),
        }
    }

    fn neg(g: &mut Graph, a: &Jet) -> Jet {
        let n = a.gradient.len();
        Jet {
            value: g.neg(a.value),
            gradient: a.gradient.iter().map(|&d| g.neg(d)).collect(),
            hessian: symmetric(n, |k, l| g.neg(a.hessian[k][l])),
        }
    }

    /// ∇(ab) = a∇b + b∇a, ∇²(ab) = a∇²b + b∇²a + ∇a∇bᵀ + ∇b∇aᵀ.
    fn mul(g: &mut Graph, a: &Jet, b: &Jet) -> Jet {
        let n = a.gradient.len();
        let gradient = (0..n)
            .map(|k| {
                let x = g.mul(a.value, b.gradient[k]);
                let y = g.mul(b.value, a.gradient[k]);
                g.add(x, y)
            })
            .collect();
        let hessian = symmetric(n, |k, l| {
            let terms = [
                g.mul(a.value, b.hessian[k][l]),
                g.mul(b.value, a.hessian[k][l]),
                g.mul(a.gradient[k], b.gradient[l]),
                g.mul(b.gradient[k], a.gradient[l]),
            ];
            g.sum(terms)
        });
        Jet {
            value: g.mul(a.value, b.value),
            gradient,
            hessian,
        }
    }
}

/// What the measures are built from.
pub struct Inputs<'a> {
    /// J in the first link's frame (θ1-free for a revolute base), m × n.
    pub jacobian: &'a [Vec<Id>],
    /// Its Gram matrix J Jᵀ, m × m.
    pub gram: &'a [Vec<Id>],
    /// D = det(J Jᵀ) by Cauchy–Binet.
    pub det_jjt: Id,
    /// The manipulability with its O(n²) derivatives.
    pub manipulability: &'a Jet,
    /// Each joint's limits, where given (empty: none).
    pub limits: &'a [Option<(f64, f64)>],
}

/// The jet of criterion `c`. The default criterion returns the manipulability's jet
/// itself, so that the generated code for it is what it was before criteria existed.
pub fn criterion(g: &mut Graph, c: &Criterion, inputs: &Inputs) -> Jet {
    let n = inputs.manipulability.gradient.len();
    let constant = |g: &mut Graph, v: Id| {
        let zero = g.constant(0.0);
        Jet {
            value: v,
            gradient: vec![zero; n],
            hessian: vec![vec![zero; n]; n],
        }
    };
    match c {
        Criterion::Const(v) => {
            let v = g.constant(*v);
            constant(g, v)
        }
        Criterion::Param(k) => {
            let v = g.param(*k as u16);
            constant(g, v)
        }
        Criterion::Joint(i) => {
            let v = g.var(*i as u16);
            Jet::differentiate(g, v, n)
        }
        Criterion::Measure(m) => measure(g, *m, inputs),
        Criterion::Neg(a) => {
            let a = criterion(g, a, inputs);
            Jet::neg(g, &a)
        }
        Criterion::Binary(op, a, b) => {
            let (a, b) = (criterion(g, a, inputs), criterion(g, b, inputs));
            match op {
                BinOp::Add => Jet::add(g, &a, &b),
                BinOp::Sub => {
                    let nb = Jet::neg(g, &b);
                    Jet::add(g, &a, &nb)
                }
                BinOp::Mul => Jet::mul(g, &a, &b),
                BinOp::Div => {
                    // a · (1/b): (1/b)′ = −1/b², (1/b)″ = 2/b³
                    let one = g.constant(1.0);
                    let v = g.div(one, b.value);
                    let v2 = g.powi(v, 2);
                    let d1 = g.neg(v2);
                    let v3 = g.powi(v, 3);
                    let two = g.constant(2.0);
                    let d2 = g.mul(two, v3);
                    let inv = Jet::chain(g, &b, v, d1, d2);
                    Jet::mul(g, &a, &inv)
                }
            }
        }
        Criterion::Powi(a, k) => {
            let u = criterion(g, a, inputs);
            let k = *k;
            if k == 0 {
                let one = g.constant(1.0);
                return constant(g, one);
            }
            let v = g.powi(u.value, k);
            let p1 = g.powi(u.value, k - 1);
            let c1 = g.constant(f64::from(k));
            let d1 = g.mul(c1, p1);
            let p2 = g.powi(u.value, k - 2);
            let c2 = g.constant(f64::from(k) * f64::from(k - 1));
            let d2 = g.mul(c2, p2);
            Jet::chain(g, &u, v, d1, d2)
        }
        Criterion::Call(f, a) => {
            let u = criterion(g, a, inputs);
            let x = u.value;
            let (v, d1, d2) = match f {
                Function::Sqrt => {
                    // (√u)′ = 1/(2√u), (√u)″ = −(√u)′/(2u)
                    let v = g.sqrt(x);
                    let two = g.constant(2.0);
                    let two_v = g.mul(two, v);
                    let one = g.constant(1.0);
                    let d1 = g.div(one, two_v);
                    let two_u = g.mul(two, x);
                    let q = g.div(d1, two_u);
                    (v, d1, g.neg(q))
                }
                Function::Sin => {
                    let (s, c) = (g.sin(x), g.cos(x));
                    (s, c, g.neg(s))
                }
                Function::Cos => {
                    let (s, c) = (g.sin(x), g.cos(x));
                    (c, g.neg(s), g.neg(c))
                }
                Function::Exp => {
                    let e = g.exp(x);
                    (e, e, e)
                }
                Function::Ln => {
                    let one = g.constant(1.0);
                    let d1 = g.div(one, x);
                    let sq = g.powi(d1, 2);
                    (g.ln(x), d1, g.neg(sq))
                }
            };
            Jet::chain(g, &u, v, d1, d2)
        }
    }
}

/// One built-in measure's jet.
fn measure(g: &mut Graph, m: Measure, inputs: &Inputs) -> Jet {
    let n = inputs.manipulability.gradient.len();
    match m {
        Measure::Manipulability => inputs.manipulability.clone(),
        Measure::InverseCondition | Measure::MinSingularValue => {
            // G = J_xy J_xyᵀ = [[a, b], [b, c]]: λ_max = (a + c + disc)/2 with
            // disc = sqrt((a − c)² + 4b²), λ_min = det G/λ_max (no cancellation), so
            // σ_min/σ_max = 2 sqrt(det G)/(a + c + disc), σ_min = sqrt(2 det G/(a + c + disc)).
            // G is the position block of J Jᵀ
            let gram = inputs.gram;
            let (a, b, c) = (gram[0][0], gram[0][1], gram[1][1]);
            // det G: D itself for a position task; a sum of squared 2×2 minors of J_xy otherwise
            let det = if inputs.jacobian.len() == 2 {
                inputs.det_jjt
            } else {
                squared_minors(g, &inputs.jacobian[..2])
            };
            let diff = g.sub(a, c);
            let d2 = g.powi(diff, 2);
            let b2 = g.powi(b, 2);
            let four = g.constant(4.0);
            let fb2 = g.mul(four, b2);
            let under = g.add(d2, fb2);
            let disc = g.sqrt(under);
            let tr = g.add(a, c);
            let s = g.add(tr, disc);
            let two = g.constant(2.0);
            let value = if m == Measure::InverseCondition {
                let root = g.sqrt(det);
                let num = g.mul(two, root);
                g.div(num, s)
            } else {
                let num = g.mul(two, det);
                let q = g.div(num, s);
                g.sqrt(q)
            };
            Jet::differentiate(g, value, n)
        }
        Measure::JointLimits | Measure::JointLimitBarrier => {
            let terms: Vec<Id> = inputs
                .limits
                .iter()
                .enumerate()
                .filter_map(|(k, l)| l.map(|l| (k, l)))
                .map(|(k, (lo, hi))| {
                    let q = g.var(k as u16);
                    if m == Measure::JointLimits {
                        // ((θ − θ̄)/(hi − lo))²
                        let mid = g.constant(-(lo + hi) / 2.0);
                        let off = g.add(q, mid);
                        let inv_w = g.constant(1.0 / (hi - lo));
                        let t = g.mul(off, inv_w);
                        g.powi(t, 2)
                    } else {
                        // ((hi − lo)/(2 sqrt((hi − θ)(θ − lo))))²: infinite at a limit, NaN beyond
                        let (hi_c, lo_c) = (g.constant(hi), g.constant(-lo));
                        let nq = g.neg(q);
                        let up = g.add(hi_c, nq);
                        let down = g.add(q, lo_c);
                        let prod = g.mul(up, down);
                        let root = g.sqrt(prod);
                        let half_w = g.constant((hi - lo) / 2.0);
                        let t = g.div(half_w, root);
                        g.powi(t, 2)
                    }
                })
                .collect();
            let sum = g.sum(terms);
            let value = g.neg(sum);
            Jet::differentiate(g, value, n)
        }
    }
}
