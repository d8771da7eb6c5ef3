//! The kinematic model of an [`ArmSpec`] as symbolic expressions: f, J, ∇²F_i,
//! D, H, ∇H, ∇²H, Eq. 11's Z, the adjugate null basis, g and y.
//!
//! Formulation, chosen to keep expressions small as n grows:
//! - f is built from suffix sums p_j = ℓ_j + p_{j+1} of the link vectors, so the
//!   derivatives of f (J, ∇²F_i, and the third derivatives inside ∇²H) hash-cons
//!   onto the same few vectors: ∂f/∂θ_j = R90 p_j, ∂²f/∂θ_i∂θ_j = −p_{max(i,j)}.
//! - D, the value, is the Cauchy–Binet sum of squared m×m minors of J: a sum of
//!   squares that keeps its relative accuracy as D → 0.
//! - ∇D and ∇²D are derivatives of det(J Jᵀ) (the same function) assembled from
//!   prefix and suffix sums along the chain (`chain.rs`): O(n²) operations, where
//!   differentiating det(J Jᵀ) generically is O(n³).
//! - ∇H = ∇D/(2H) and ∇²H = (∇²D − 2∇H∇Hᵀ)/(2H), instead of differentiating sqrt twice.
//! - y = ∂(Z_adjᵀ∇H)/∂θ is assembled from ∂Z_adj/∂θ and ∇²H (Eq. 13).

use nullspace_core::Quantity;

use crate::chain::det_derivatives;
use crate::jet::{self, Jet};
use crate::matrix::{adjugate_matrix, minor, squared_minors, symmetric};
use crate::spec::{ArmSpec, JointKind, Task, Value};
use crate::sym::{Graph, Id};

/// Every output of the model, as ids into `graph`. Matrices are row-major `Vec`s.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![], criterion: Default::default(), limits: vec![] };
/// let model = nullspace_codegen::model::Model::build(&spec);
/// // Evaluate f at θ = 0 with the interpreter: the arm stretched along x.
/// let v = model.graph.eval(&[0.0; 3], &[]);
/// assert_eq!(v[model.position[0].0 as usize], 7.5);
/// assert_eq!(model.jacobian.len(), 2);
/// ```
#[derive(Clone)]
pub struct Model {
    /// The expression DAG.
    pub graph: Graph,
    /// n, m, r.
    pub n: usize,
    /// Task dimension.
    pub m: usize,
    /// Redundancy.
    pub r: usize,
    /// f (m).
    pub position: Vec<Id>,
    /// J (m × n).
    pub jacobian: Vec<Vec<Id>>,
    /// ∇²F_i (m × n × n).
    pub task_hessians: Vec<Vec<Vec<Id>>>,
    /// D = det(J Jᵀ) by Cauchy–Binet.
    pub det_jjt: Id,
    /// D with ∇D and ∇²D (in the first link's frame; D is the same in any): what a
    /// certificate of the manipulability's critical points evaluates, without √.
    pub det: Jet,
    /// H = sqrt(D).
    pub manipulability: Id,
    /// ∇H (n).
    pub gradient: Vec<Id>,
    /// ∇²H (n × n).
    pub hessian: Vec<Vec<Id>>,
    /// The criterion H(θ) with its gradient and Hessian (the manipulability's own ids
    /// by default); g, y, λ and ZᵀBZ are built on it.
    pub criterion: Jet,
    /// Z of Eq. 11 (n × r).
    pub null_basis: Vec<Vec<Id>>,
    /// det(J_m)·Z, the adjugate basis (n × r).
    pub adjugate: Vec<Vec<Id>>,
    /// g = Z_adjᵀ∇H (r).
    pub g: Vec<Id>,
    /// y = ∂g/∂θ (r × n).
    pub y: Vec<Vec<Id>>,
    /// λ = (J Jᵀ)⁻¹ J ∇H (Eq. 9), through adj(J Jᵀ)/D.
    pub lambda: Vec<Id>,
    /// J̇ = Σ_k ∂J/∂θ_k θ̇_k (m × n), over the velocity variables θ̇ ([`Graph::velocity`]).
    pub jacobian_dot: Vec<Vec<Id>>,
    /// The bias acceleration J̇θ̇ (m): the task acceleration at zero joint acceleration.
    pub bias_acceleration: Vec<Id>,
    /// Z_adjᵀ B Z_adj (r × r), the reduced Hessian, with B = ∇²H − Σ λ_i ∇²F_i (Eq. 10, sign corrected).
    pub reduced_hessian: Vec<Vec<Id>>,
}

fn value(g: &mut Graph, v: Value) -> Id {
    match v {
        Value::Const(c) => g.constant(c),
        Value::Param(k) => g.param(k),
    }
}

impl Model {
    /// Builds every quantity for the spec.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
    /// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
    /// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![], criterion: Default::default(), limits: vec![] };
    /// let model = nullspace_codegen::model::Model::build(&spec);
    /// let v = model.graph.eval(&[0.3, 1.2, -0.7], &[]);
    /// assert!(v[model.manipulability.0 as usize] > 0.0);
    /// ```
    pub fn build(spec: &ArmSpec) -> Model {
        let (n, m) = (spec.n(), spec.m());
        let mut g = Graph::new();
        let (position, relative, turn) = forward_kinematics(&mut g, spec);
        let (jacobian, task_hessians) = derivatives(&mut g, &position, n);
        // what a base rotation leaves unchanged comes from the arm seen from its first link
        let (jacobian_rel, task_hessians_rel) = if spec.joints[0].kind == JointKind::Revolute {
            base_frame_derivatives(&mut g, &relative, n)
        } else {
            (jacobian.clone(), task_hessians.clone())
        };
        let kinds: Vec<JointKind> = spec.joints.iter().map(|j| j.kind).collect();
        let h = manipulability(&mut g, &jacobian_rel, &kinds, turn.is_some());
        let inputs = jet::Inputs {
            jacobian: &jacobian_rel,
            gram: &h.gram,
            det_jjt: h.det_jjt,
            manipulability: &h.jet,
            limits: &spec.limits,
        };
        let criterion = jet::criterion(&mut g, &spec.criterion, &inputs);
        let (adjugate, null_basis) = null_bases(&mut g, &jacobian_rel, n);
        let (gvec, y) = optimality_constraint(&mut g, &adjugate, &criterion);
        let (mut lambda, reduced_hessian) = second_order(
            &mut g,
            &jacobian_rel,
            &task_hessians_rel,
            &adjugate,
            (&h.gram, h.det_jjt),
            &criterion,
        );
        // λ in the world frame: λ = R(β) λ′ on the position rows
        if let Some((c, s)) = turn {
            let (cx, sy) = (g.mul(c, lambda[0]), g.mul(s, lambda[1]));
            let (sx, cy) = (g.mul(s, lambda[0]), g.mul(c, lambda[1]));
            lambda[0] = g.sub(cx, sy);
            lambda[1] = g.add(sx, cy);
        }
        let (jacobian_dot, bias_acceleration) = velocity_terms(&mut g, &task_hessians);
        Model {
            jacobian_dot,
            bias_acceleration,
            lambda,
            reduced_hessian,
            graph: g,
            n,
            m,
            r: n - m,
            position,
            jacobian,
            task_hessians,
            det_jjt: h.det_jjt,
            det: h.det.clone(),
            manipulability: h.jet.value,
            gradient: h.jet.gradient,
            hessian: h.jet.hessian,
            criterion,
            null_basis,
            adjugate,
            g: gvec,
            y,
        }
    }
}

impl Model {
    /// The expressions of one quantity of the table, flattened as its shape says
    /// (row-major, matrix after matrix).
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
    /// use nullspace_core::Quantity;
    /// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
    /// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![], criterion: Default::default(), limits: vec![] };
    /// let model = nullspace_codegen::model::Model::build(&spec);
    /// for q in Quantity::ALL {
    ///     assert_eq!(model.roots(q).len(), q.shape().len(3, 2), "{}", q.name());
    /// }
    /// ```
    pub fn roots(&self, q: Quantity) -> Vec<Id> {
        let flat = |m: &[Vec<Id>]| m.iter().flatten().copied().collect::<Vec<Id>>();
        match q {
            Quantity::Position => self.position.clone(),
            Quantity::Jacobian => flat(&self.jacobian),
            Quantity::TaskHessians => self.task_hessians.iter().flat_map(|h| flat(h)).collect(),
            Quantity::DetJjt => vec![self.det_jjt],
            Quantity::Manipulability => vec![self.manipulability],
            Quantity::ManipulabilityGradient => self.gradient.clone(),
            Quantity::ManipulabilityHessian => flat(&self.hessian),
            Quantity::Criterion => vec![self.criterion.value],
            Quantity::CriterionGradient => self.criterion.gradient.clone(),
            Quantity::CriterionHessian => flat(&self.criterion.hessian),
            Quantity::NullBasis => flat(&self.null_basis),
            Quantity::AdjugateNullBasis => flat(&self.adjugate),
            Quantity::OptimalityConstraint => self.g.clone(),
            Quantity::ConstraintJacobian => flat(&self.y),
            Quantity::AdjugateReducedHessian => flat(&self.reduced_hessian),
        }
    }
}

/// f (Eq. 16) from suffix sums of the link vectors: absolute angles φ_k, link vectors
/// ℓ_k, and p_j = ℓ_j + p_{j+1} tip to base, so that the derivatives of f hash-cons onto
/// the same few vectors (∂f/∂θ_j = R90 p_j, ∂²f/∂θ_i∂θ_j = −p_{max(i,j)}).
///
/// Returns f, f′ and (cos β, sin β) for a revolute base; f′ is the same arm seen from its first link: with a revolute base, f′ is f
/// with the base angle β = θ1 + offset left out, and f = R(β) f′ (φ = β + φ′). Rotating
/// the whole arm turns J's position rows and leaves every minor of J unchanged, so D, H,
/// Z_adj, g, y and ZᵀBZ are functions of f′ alone: they need n − 1 sines and cosines, not
/// n, and their θ1 derivatives are exactly zero rather than rounding noise. A prismatic
/// base has no such symmetry, and f′ = f.
fn forward_kinematics(g: &mut Graph, spec: &ArmSpec) -> (Vec<Id>, Vec<Id>, Option<(Id, Id)>) {
    let n = spec.n();
    let revolute_base = spec.joints[0].kind == JointKind::Revolute;
    let mut phi = g.constant(0.0);
    let mut links = Vec::with_capacity(n);
    let mut base = None;
    for (k, joint) in spec.joints.iter().enumerate() {
        let theta = value(g, joint.theta);
        let a = value(g, joint.a);
        let q = g.var(k as u16);
        let length = match joint.kind {
            JointKind::Revolute => {
                let t = g.add(q, theta);
                if k == 0 {
                    // the base angle β turns everything: it is applied once, at the end
                    base = Some(t);
                } else {
                    phi = g.add(phi, t);
                }
                a
            }
            JointKind::Prismatic => {
                phi = g.add(phi, theta);
                g.add(a, q)
            }
        };
        let (c, s) = (g.cos(phi), g.sin(phi));
        links.push((g.mul(length, c), g.mul(length, s)));
    }
    debug_assert_eq!(base.is_some(), revolute_base);
    // p′_j = ℓ′_j + p′_{j+1}, tip to base.
    let (mut px, mut py) = (g.constant(0.0), g.constant(0.0));
    for &(lx, ly) in links.iter().rev() {
        px = g.add(lx, px);
        py = g.add(ly, py);
    }
    let mut relative = vec![px, py];
    if spec.task == Task::Pose {
        relative.push(phi);
    }
    let Some(beta) = base else {
        return (relative.clone(), relative, None);
    };
    let (c, s) = (g.cos(beta), g.sin(beta));
    let (cx, sy, sx, cy) = (g.mul(c, px), g.mul(s, py), g.mul(s, px), g.mul(c, py));
    let mut position = vec![g.sub(cx, sy), g.add(sx, cy)];
    if spec.task == Task::Pose {
        position.push(g.add(beta, phi));
    }
    (position, relative, Some((c, s)))
}

/// J (Eqs. 3, 17) and the task Hessians ∇²F_i (Eq. 4), by differentiating f.
fn derivatives(g: &mut Graph, position: &[Id], n: usize) -> (Vec<Vec<Id>>, Vec<Vec<Vec<Id>>>) {
    let jacobian: Vec<Vec<Id>> = position
        .iter()
        .map(|&f| (0..n).map(|k| g.diff(f, k as u16)).collect())
        .collect();
    let task_hessians: Vec<Vec<Vec<Id>>> = jacobian
        .iter()
        .map(|row| symmetric(n, |k, l| g.diff(row[k], l as u16)))
        .collect();

    (jacobian, task_hessians)
}

/// J′ = R(−β) J and ∇²F′_i = Σ_j R(−β)_ij ∇²F_j for a revolute base (β its angle): the
/// Jacobian and task Hessians turned into the first link's frame, from f′ alone. Columns
/// k ≥ 2 differentiate f′; the base's column is ∂f/∂θ1 turned back, R90 p′ (and 1 for φ),
/// and its second derivative −p′ (0 for φ). Every entry is free of θ1.
fn base_frame_derivatives(
    g: &mut Graph,
    relative: &[Id],
    n: usize,
) -> (Vec<Vec<Id>>, Vec<Vec<Vec<Id>>>) {
    let (px, py) = (relative[0], relative[1]);
    let jacobian: Vec<Vec<Id>> = relative
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            let base = match i {
                0 => g.neg(py),
                1 => px,
                _ => g.constant(1.0),
            };
            std::iter::once(base)
                .chain((1..n).map(|k| g.diff(f, k as u16)))
                .collect()
        })
        .collect();
    let task_hessians: Vec<Vec<Vec<Id>>> = jacobian
        .iter()
        .enumerate()
        .map(|(i, row)| {
            symmetric(n, |k, l| match (k, l) {
                (0, 0) if i < 2 => g.neg(relative[i]),
                (0, 0) => g.constant(0.0),
                _ => g.diff(row[k], l as u16),
            })
        })
        .collect();
    (jacobian, task_hessians)
}

/// J̇ (row i, column c: Σ_k ∇²F_i[c][k] θ̇_k, the task Hessians of Eq. 4 contracted with
/// θ̇) and the bias acceleration J̇θ̇ = θ̇ᵀ∇²F_i θ̇.
fn velocity_terms(g: &mut Graph, task_hessians: &[Vec<Vec<Id>>]) -> (Vec<Vec<Id>>, Vec<Id>) {
    let n = task_hessians[0].len();
    let qd: Vec<Id> = (0..n).map(|k| g.velocity(k as u16)).collect();
    let jacobian_dot: Vec<Vec<Id>> = task_hessians
        .iter()
        .map(|h| {
            (0..n)
                .map(|c| {
                    let terms: Vec<Id> = (0..n).map(|k| g.mul(h[c][k], qd[k])).collect();
                    g.sum(terms)
                })
                .collect()
        })
        .collect();
    let bias = jacobian_dot
        .iter()
        .map(|row| {
            let terms: Vec<Id> = (0..n).map(|c| g.mul(row[c], qd[c])).collect();
            g.sum(terms)
        })
        .collect();
    (jacobian_dot, bias)
}

/// D, H and their derivatives, with the Gram matrix they come from.
struct Manipulability {
    /// J Jᵀ (m × m).
    gram: Vec<Vec<Id>>,
    /// D = det(J Jᵀ), by Cauchy–Binet.
    det_jjt: Id,
    /// D with ∇D and ∇²D.
    det: Jet,
    /// H = sqrt(D) (Eq. 15) with ∇H and ∇²H.
    jet: Jet,
}

/// D by Cauchy–Binet (a sum of squares, accurate near singularities); ∇D and ∇²D in
/// O(n²) from prefix and suffix sums along the chain (`chain.rs`); ∇H = ∇D/(2H),
/// ∇²H = (∇²D − 2∇H∇Hᵀ)/(2H) (Eqs. 6–10).
fn manipulability(
    g: &mut Graph,
    jacobian: &[Vec<Id>],
    kinds: &[JointKind],
    invariant_base: bool,
) -> Manipulability {
    let (m, n) = (jacobian.len(), kinds.len());
    let det_jjt = cauchy_binet(g, jacobian, kinds);
    let manipulability = g.sqrt(det_jjt);

    let gram: Vec<Vec<Id>> = (0..m)
        .map(|a| {
            (0..m)
                .map(|b| {
                    let terms: Vec<Id> = (0..n)
                        .map(|c| g.mul(jacobian[a][c], jacobian[b][c]))
                        .collect();
                    g.sum(terms)
                })
                .collect()
        })
        .collect();
    let (grad_d, hess_d) = det_derivatives(g, jacobian, kinds, &gram, invariant_base);

    // one division, shared: 1/(2H)
    let two = g.constant(2.0);
    let one = g.constant(1.0);
    let two_h = g.mul(two, manipulability);
    let inv = g.div(one, two_h);
    let gradient: Vec<Id> = grad_d.iter().map(|&d| g.mul(d, inv)).collect();
    // ∇²H_kl = ∇²D_kl/(2H) − ∇H_k (∇H_l/H)
    let two_inv = g.mul(two, inv);
    let scaled: Vec<Id> = gradient.iter().map(|&d| g.mul(d, two_inv)).collect();
    let hessian = symmetric(n, |k, l| {
        let dd = g.mul(hess_d[k][l], inv);
        let gg = g.mul(gradient[k], scaled[l]);
        g.sub(dd, gg)
    });

    Manipulability {
        gram,
        det_jjt,
        det: Jet {
            value: det_jjt,
            gradient: grad_d,
            hessian: hess_d,
        },
        jet: Jet {
            value: manipulability,
            gradient,
            hessian,
        },
    }
}

/// D = det(J Jᵀ) as a sum of squared minors (Cauchy–Binet), which keeps its relative
/// accuracy as D → 0. For a pose task the orientation row e (1 on revolute joints, 0 on
/// prismatic ones) is eliminated first: with N = eᵀe and P = I − e eᵀ/N,
/// det(J Jᵀ) = N · det((J_xy P)(J_xy P)ᵀ) (the Schur complement of eᵀe), so D is a sum
/// of C(n, 2) squared 2×2 minors of J_xy P rather than C(n, 3) squared 3×3 minors of J.
fn cauchy_binet(g: &mut Graph, jacobian: &[Vec<Id>], kinds: &[JointKind]) -> Id {
    let n = kinds.len();
    if jacobian.len() == 2 {
        return squared_minors(g, jacobian);
    }
    let revolute = kinds.iter().filter(|&&k| k == JointKind::Revolute).count();
    if revolute == 0 {
        return g.constant(0.0);
    }
    let inv_n = g.constant(1.0 / revolute as f64);
    let projected: Vec<Vec<Id>> = jacobian[..2]
        .iter()
        .map(|row| {
            let picked: Vec<Id> = (0..n)
                .filter(|&c| kinds[c] == JointKind::Revolute)
                .map(|c| row[c])
                .collect();
            let total = g.sum(picked);
            let mean = g.mul(total, inv_n);
            (0..n)
                .map(|c| match kinds[c] {
                    JointKind::Revolute => g.sub(row[c], mean),
                    JointKind::Prismatic => row[c],
                })
                .collect()
        })
        .collect();
    let s = squared_minors(g, &projected);
    let count = g.constant(revolute as f64);
    g.mul(count, s)
}

/// The adjugate null basis Z_adj = det(J_m)·Z (signed m×m minors of J, smooth) and
/// Eq. 11's Z = Z_adj / det J_m.
fn null_bases(g: &mut Graph, jacobian: &[Vec<Id>], n: usize) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
    let m = jacobian.len();
    let r = n - m;
    let mut adjugate = vec![vec![g.constant(0.0); r]; n];
    for k in 0..r {
        let mut s: Vec<usize> = (0..m).collect();
        s.push(m + k);
        for i in 0..=m {
            let rest: Vec<usize> = s
                .iter()
                .enumerate()
                .filter(|&(p, _)| p != i)
                .map(|(_, &c)| c)
                .collect();
            let v = minor(g, jacobian, &rest);
            adjugate[s[i]][k] = if (i + m + 1).is_multiple_of(2) {
                v
            } else {
                g.neg(v)
            };
        }
    }
    let cols: Vec<usize> = (0..m).collect();
    let det_jm = minor(g, jacobian, &cols);
    let null_basis: Vec<Vec<Id>> = (0..n)
        .map(|i| {
            (0..r)
                .map(|k| match i {
                    _ if i < m => g.div(adjugate[i][k], det_jm),
                    _ if i == m + k => g.constant(-1.0),
                    _ => g.constant(0.0),
                })
                .collect()
        })
        .collect();

    (adjugate, null_basis)
}

/// g = Z_adjᵀ∇H (Eq. 7) and y = ∂g/∂θ = (∂Z_adj/∂θ)ᵀ∇H + Z_adjᵀ∇²H (Eq. 13).
fn optimality_constraint(g: &mut Graph, adjugate: &[Vec<Id>], h: &Jet) -> (Vec<Id>, Vec<Vec<Id>>) {
    let (n, r) = (adjugate.len(), adjugate[0].len());
    let (gradient, hessian) = (&h.gradient, &h.hessian);
    let gvec: Vec<Id> = (0..r)
        .map(|k| {
            let terms: Vec<Id> = (0..n).map(|i| g.mul(adjugate[i][k], gradient[i])).collect();
            g.sum(terms)
        })
        .collect();
    let y: Vec<Vec<Id>> = (0..r)
        .map(|k| {
            (0..n)
                .map(|l| {
                    let mut terms = Vec::with_capacity(2 * n);
                    for i in 0..n {
                        let dz = g.diff(adjugate[i][k], l as u16);
                        terms.push(g.mul(dz, gradient[i]));
                        terms.push(g.mul(adjugate[i][k], hessian[i][l]));
                    }
                    g.sum(terms)
                })
                .collect()
        })
        .collect();

    (gvec, y)
}

/// λ = adj(G) J∇H / D (Eq. 9) and the reduced Hessian Z_adjᵀ B Z_adj with
/// B = ∇²H − Σ λ_i ∇²F_i (Eq. 10, sign corrected).
fn second_order(
    g: &mut Graph,
    jacobian: &[Vec<Id>],
    task_hessians: &[Vec<Vec<Id>>],
    adjugate: &[Vec<Id>],
    (gram, det_jjt): (&[Vec<Id>], Id),
    h: &Jet,
) -> (Vec<Id>, Vec<Vec<Id>>) {
    let (n, m, r) = (adjugate.len(), jacobian.len(), adjugate[0].len());
    let (gradient, hessian) = (&h.gradient, &h.hessian);
    let jgrad: Vec<Id> = (0..m)
        .map(|a| {
            let terms: Vec<Id> = (0..n).map(|c| g.mul(jacobian[a][c], gradient[c])).collect();
            g.sum(terms)
        })
        .collect();
    let adj_gram = adjugate_matrix(g, gram);
    let lambda: Vec<Id> = (0..m)
        .map(|a| {
            let terms: Vec<Id> = (0..m).map(|b| g.mul(adj_gram[a][b], jgrad[b])).collect();
            let num = g.sum(terms);
            g.div(num, det_jjt)
        })
        .collect();
    let b = symmetric(n, |k, l| {
        let terms: Vec<Id> = (0..m)
            .map(|i| {
                let t = g.mul(lambda[i], task_hessians[i][k][l]);
                g.neg(t)
            })
            .collect();
        let s = g.sum(terms);
        g.add(hessian[k][l], s)
    });
    let bz: Vec<Vec<Id>> = (0..n)
        .map(|i| {
            (0..r)
                .map(|k| {
                    let terms: Vec<Id> = (0..n).map(|j| g.mul(b[i][j], adjugate[j][k])).collect();
                    g.sum(terms)
                })
                .collect()
        })
        .collect();
    let reduced_hessian: Vec<Vec<Id>> = (0..r)
        .map(|k| {
            (0..r)
                .map(|l| {
                    let terms: Vec<Id> = (0..n).map(|i| g.mul(adjugate[i][k], bz[i][l])).collect();
                    g.sum(terms)
                })
                .collect()
        })
        .collect();

    (lambda, reduced_hessian)
}
