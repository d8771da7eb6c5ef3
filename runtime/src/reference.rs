//! The num-dual reference: `DhArm` implements [`PlanarArm`] by automatic differentiation.
//!
//! Only the forward kinematics f is written by hand ([`DhArm::forward`], generic
//! over the dual scalar); every derivative comes from forward-mode dual numbers:
//!
//! | quantity | how |
//! |---|---|
//! | J | `num_dual::jacobian` of f (`DualVec`, first order) |
//! | ∇²F_i | `num_dual::hessian` of f_i (`Dual2Vec`, second order) |
//! | H | sqrt(det(J Jᵀ)) with J from `jacobian`, det(J Jᵀ) formed directly |
//! | ∇H | `gradient` of H: `DualVec` outside, `DualVec` inside for J (2nd derivatives of f) |
//! | ∇²H | `hessian` of H: `Dual2Vec` outside, `DualVec<Dual2Vec>` inside (3rd derivatives of f) |
//! | Z (Eq. 11) | J_m⁻¹ J_r from the reference J |
//!
//! The nesting works because num-dual's drivers are generic over the inner
//! scalar: `jacobian` called on a vector of `Dual2Vec` returns a Jacobian whose
//! entries still carry the outer derivatives. det(J Jᵀ) is formed from J Jᵀ on
//! purpose, not by Cauchy–Binet as generated code does, so the two stay independent.

use nalgebra::{Const, SMatrix, SVector};
use num_dual::{Dual2Vec, DualNum, DualVec};

use crate::{BinOp, Criterion, DhArm, Function, JointKind, Measure, Op, PlanarArm, Task};

/// A dual scalar over f64 that the reference can differentiate through.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, SVector};
/// use num_dual::Dual64;
/// // d x/dθ1 of the paper's arm at θ = 0 through the reference's generic forward kinematics.
/// let q = SVector::from([Dual64::from(0.0).derivative(), Dual64::from(0.0), Dual64::from(0.0)]);
/// let x = DhArm::paper().forward(&q);
/// assert_eq!((x[0].re, x[1].eps), (7.5, 7.5));
/// ```
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

impl<const N: usize, const M: usize, const R: usize> DhArm<N, M, R> {
    /// Forward kinematics f(θ), generic over the scalar (f64 or any dual number).
    ///
    /// φ_k, the absolute angle of link k, adds θ_k (and the offset) at a revolute
    /// joint; a prismatic joint adds its fixed angle and extends its link by θ_k.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// let x = DhArm::paper().forward(&[0.0f64, 0.0, 0.0].into());
    /// assert_eq!((x[0], x[1]), (7.5, 0.0));
    /// ```
    pub fn forward<D: Scalar>(&self, q: &SVector<D, N>) -> SVector<D, M> {
        let zero = D::from(0.0);
        let (mut phi, mut x, mut y) = (zero, zero, zero);
        for (joint, &qk) in self.joints().iter().zip(q.iter()) {
            let length = match joint.kind {
                JointKind::Revolute => {
                    phi += qk + joint.theta;
                    D::from(joint.a)
                }
                JointKind::Prismatic => {
                    phi += D::from(joint.theta);
                    qk + joint.a
                }
            };
            let (s, c) = phi.sin_cos();
            x += length * c;
            y += length * s;
        }
        let mut out = SVector::<D, M>::from_element(zero);
        out[0] = x;
        out[1] = y;
        if self.task() == Task::Pose {
            out[2] = phi;
        }
        out
    }

    /// The base, the end of every link and so the tip, in the plane: the arm drawn at q.
    /// The same recursion as [`DhArm::forward`], keeping each partial sum.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// let f = DhArm::paper().frames(&[0.0, std::f64::consts::FRAC_PI_2, 0.0].into());
    /// assert_eq!(f.len(), 4);
    /// assert_eq!(f[1], [3.0, 0.0]);
    /// assert!((f[3][0] - 3.0).abs() < 1e-12 && (f[3][1] - 4.5).abs() < 1e-12);
    /// ```
    pub fn frames(&self, q: &SVector<f64, N>) -> Vec<[f64; 2]> {
        let (mut phi, mut x, mut y) = (0.0, 0.0, 0.0);
        let mut out = vec![[0.0, 0.0]];
        for (joint, &qk) in self.joints().iter().zip(q.iter()) {
            let length = match joint.kind {
                JointKind::Revolute => {
                    phi += qk + joint.theta;
                    joint.a
                }
                JointKind::Prismatic => {
                    phi += joint.theta;
                    qk + joint.a
                }
            };
            let (s, c) = phi.sin_cos();
            x += length * c;
            y += length * s;
            out.push([x, y]);
        }
        out
    }

    /// J(θ) by forward-mode AD, still generic so that outer duals can differentiate it.
    fn jacobian_generic<D: Scalar>(&self, q: &SVector<D, N>) -> SMatrix<D, M, N> {
        let (_, j) = num_dual::jacobian(|x: SVector<DualVec<D, Const<N>>, N>| self.forward(&x), q);
        j
    }

    /// H(θ) = sqrt(det(J Jᵀ)), J Jᵀ formed explicitly, generic over the scalar.
    /// NaN where rounding makes det(J Jᵀ) negative (only at kinematic singularities).
    fn manipulability_generic<D: Scalar>(&self, q: &SVector<D, N>) -> D {
        manipulability_of(&self.jacobian_generic(q))
    }

    /// The arm's criterion, its expression interpreted over the scalar.
    fn criterion_generic<D: Scalar>(&self, q: &SVector<D, N>) -> D {
        let c = self.criterion_expr();
        let needs_j = [
            Measure::Manipulability,
            Measure::InverseCondition,
            Measure::MinSingularValue,
        ]
        .iter()
        .any(|&m| c.uses(m));
        let j = needs_j.then(|| self.jacobian_generic(q));
        interpret(c, q, j.as_ref(), self.limits())
    }
}

/// sqrt(det(J Jᵀ)), J Jᵀ formed explicitly.
fn manipulability_of<D: Scalar, const M: usize, const N: usize>(j: &SMatrix<D, M, N>) -> D {
    let g = SMatrix::<D, M, M>::from_fn(|r, c| {
        (0..N).fold(D::from(0.0), |acc, k| acc + j[(r, k)] * j[(c, k)])
    });
    let det = if M == 2 {
        g[(0, 0)] * g[(1, 1)] - g[(0, 1)] * g[(1, 0)]
    } else {
        g[(0, 0)] * (g[(1, 1)] * g[(2, 2)] - g[(1, 2)] * g[(2, 1)])
            - g[(0, 1)] * (g[(1, 0)] * g[(2, 2)] - g[(1, 2)] * g[(2, 0)])
            + g[(0, 2)] * (g[(1, 0)] * g[(2, 1)] - g[(1, 1)] * g[(2, 0)])
    };
    det.sqrt()
}

/// The eigenvalues (λ_min, λ_max) of G = J_xy J_xyᵀ, J_xy the position rows, from
/// the 2×2 closed form; λ_min = det G/λ_max avoids the cancellation of (tr − disc)/2.
fn position_gram_eigenvalues<D: Scalar, const M: usize, const N: usize>(
    j: &SMatrix<D, M, N>,
) -> (D, D) {
    let dot = |a: usize, b: usize| (0..N).fold(D::from(0.0), |acc, k| acc + j[(a, k)] * j[(b, k)]);
    let (a, b, c) = (dot(0, 0), dot(0, 1), dot(1, 1));
    let disc = ((a - c).powi(2) + b.powi(2) * 4.0).sqrt();
    let max = (a + c + disc) * 0.5;
    (((a * c) - b * b) / max, max)
}

/// A criterion's value over the scalar D (Eq. 5's H, for any expression).
///
/// A stack machine over the postfix steps, not a recursion over the tree: a criterion
/// at the derive's size bound nests 340 deep, and with dual numbers in every frame the
/// recursion overran a 2 MB thread stack. The steps evaluate in the tree's order, so the
/// values are the recursion's.
fn interpret<D: Scalar, const M: usize, const N: usize>(
    c: &Criterion,
    q: &SVector<D, N>,
    j: Option<&SMatrix<D, M, N>>,
    limits: &[Option<(f64, f64)>; N],
) -> D {
    let limited = || {
        q.iter()
            .zip(limits)
            .filter_map(|(&x, l)| l.map(|(lo, hi)| (x, lo, hi)))
    };
    let measure = |m: Measure| match m {
        Measure::Manipulability => manipulability_of(j.expect("J is computed for it")),
        Measure::InverseCondition => {
            let (min, max) = position_gram_eigenvalues(j.expect("J is computed for it"));
            (min / max).sqrt()
        }
        Measure::MinSingularValue => position_gram_eigenvalues(j.expect("J is computed for it"))
            .0
            .sqrt(),
        Measure::JointLimits => limited().fold(D::from(0.0), |acc, (x, lo, hi)| {
            acc - ((x - (lo + hi) * 0.5) / (hi - lo)).powi(2)
        }),
        // (hi − lo)²/(4(hi − θ)(θ − lo)) as a square over a square root: infinite at
        // a limit and NaN beyond, rather than finite with the wrong sign
        Measure::JointLimitBarrier => limited().fold(D::from(0.0), |acc, (x, lo, hi)| {
            let root = ((-x + hi) * (x - lo)).sqrt();
            acc - (D::from(hi - lo) / (root * 2.0)).powi(2)
        }),
    };
    let mut stack: Vec<D> = Vec::new();
    let pop = |stack: &mut Vec<D>| stack.pop().expect("a criterion's steps are well formed");
    for op in c.postfix() {
        let v = match op {
            Op::Const(v) => D::from(v),
            Op::Joint(i) => q[i],
            // a reference criterion is bound: `with_criterion` refuses parameters
            Op::Param(_) => D::from(f64::NAN),
            Op::Measure(m) => measure(m),
            Op::Neg => -pop(&mut stack),
            Op::Binary(op) => {
                let y = pop(&mut stack);
                let x = pop(&mut stack);
                match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => x / y,
                }
            }
            Op::Powi(k) => pop(&mut stack).powi(k),
            Op::Call(f) => {
                let x = pop(&mut stack);
                match f {
                    Function::Sqrt => x.sqrt(),
                    Function::Sin => x.sin(),
                    Function::Cos => x.cos(),
                    Function::Exp => x.exp(),
                    Function::Ln => x.ln(),
                }
            }
        };
        stack.push(v);
    }
    pop(&mut stack)
}

impl<const N: usize, const M: usize, const R: usize> PlanarArm<N, M, R> for DhArm<N, M, R> {
    fn joint_kinds(&self) -> [JointKind; N] {
        self.joints().map(|j| j.kind)
    }

    fn position(&self, q: &SVector<f64, N>) -> SVector<f64, M> {
        self.forward(q)
    }

    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, M, N> {
        self.jacobian_generic(q)
    }

    fn task_hessians(&self, q: &SVector<f64, N>) -> [SMatrix<f64, N, N>; M] {
        core::array::from_fn(|i| {
            let (_, _, h) = num_dual::hessian(
                |x: SVector<Dual2Vec<f64, Const<N>>, N>| self.forward(&x)[i],
                q,
            );
            h
        })
    }

    fn manipulability(&self, q: &SVector<f64, N>) -> f64 {
        // det(J Jᵀ) formed directly can round below zero at a singularity; H is 0 there.
        let h = self.manipulability_generic(q);
        if h.is_nan() { 0.0 } else { h }
    }

    fn manipulability_gradient(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        let (_, g) = num_dual::gradient(
            |x: SVector<DualVec<f64, Const<N>>, N>| self.manipulability_generic(&x),
            q,
        );
        g
    }

    fn manipulability_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let (_, _, h) = num_dual::hessian(
            |x: SVector<Dual2Vec<f64, Const<N>>, N>| self.manipulability_generic(&x),
            q,
        );
        h
    }

    fn criterion(&self, q: &SVector<f64, N>) -> f64 {
        if self.criterion_expr().is_default() {
            return self.manipulability(q);
        }
        self.criterion_generic(q)
    }

    fn criterion_gradient(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        let (_, g) = num_dual::gradient(
            |x: SVector<DualVec<f64, Const<N>>, N>| self.criterion_generic(&x),
            q,
        );
        g
    }

    fn criterion_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let (_, _, h) = num_dual::hessian(
            |x: SVector<Dual2Vec<f64, Const<N>>, N>| self.criterion_generic(&x),
            q,
        );
        h
    }

    fn joint_limits(&self) -> [Option<(f64, f64)>; N] {
        *self.limits()
    }

    fn null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        crate::null_basis::eq11(&self.jacobian(q))
    }

    fn det_jjt(&self, q: &SVector<f64, N>) -> f64 {
        crate::minors::det_jjt(&self.jacobian(q))
    }

    fn adjugate_null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        crate::minors::adjugate_null_basis(&self.jacobian(q))
    }

    fn optimality_constraint(&self, q: &SVector<f64, N>) -> (SVector<f64, R>, SMatrix<f64, R, N>) {
        let o = crate::Optimality::new(&self.evaluate(q), crate::NullBasis::Adjugate);
        (o.g, o.y)
    }

    fn adjugate_reduced_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, R, R> {
        crate::Optimality::new(&self.evaluate(q), crate::NullBasis::Adjugate).reduced_hessian
    }

    // one evaluation for the cell, not one per quantity
    fn map_cell(&self, q: &SVector<f64, N>) -> crate::MapCell<N, M, R> {
        let e = self.evaluate(q);
        let o = crate::Optimality::new(&e, crate::NullBasis::Adjugate);
        crate::MapCell {
            position: e.position,
            jacobian: e.jacobian,
            det_jjt: e.det_jjt,
            optimality_constraint: o.g,
            adjugate_reduced_hessian: o.reduced_hessian,
        }
    }
}
