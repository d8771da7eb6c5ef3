//! An arm known only at run time, evaluated by interpreting the codegen's symbolic
//! model: the very expressions `#[derive(PlanarArm)]` emits, without compiling them.

use nullspace_codegen::model::Model;
use nullspace_codegen::spec::{ArmSpec, JointKind as SpecKind};
use nullspace_codegen::sym::Id;
use nullspace_runtime::{Evaluation, JointKind, PlanarArm, SMatrix, SVector};

/// The model of a spec with its parameter values, as a [`PlanarArm`].
///
/// # Example
/// ```
/// use nullspace_cli::{description, interpreted::Interpreted};
/// use nullspace_runtime::{PlanarArm, SVector};
/// let d = description::parse("arm.toml",
///     "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3).as_str()).unwrap();
/// let arm = Interpreted::<3, 2, 1>::new(&d.spec, vec![]).unwrap();
/// let x = arm.position(&SVector::from([0.0, 0.0, 0.0]));
/// assert!((x[0] - 3.0).abs() < 1e-15);
/// ```
pub struct Interpreted<const N: usize, const M: usize, const R: usize> {
    model: Model,
    params: Vec<f64>,
    kinds: [JointKind; N],
    plans: Plans,
}

/// For each method, the nodes its outputs depend on: a call evaluates only those
/// (J alone needs a small part of a graph that also holds ∇²H and ZᵀBZ).
struct Plans {
    position: Vec<Id>,
    jacobian: Vec<Id>,
    task_hessians: Vec<Id>,
    det_jjt: Vec<Id>,
    manipulability: Vec<Id>,
    gradient: Vec<Id>,
    hessian: Vec<Id>,
    null_basis: Vec<Id>,
    adjugate: Vec<Id>,
    constraint: Vec<Id>,
    curvature: Vec<Id>,
    evaluate: Vec<Id>,
}

impl Plans {
    fn new(m: &Model) -> Self {
        let flat = |x: &[Vec<Id>]| x.iter().flatten().copied().collect::<Vec<Id>>();
        let hessians: Vec<Id> = m.task_hessians.iter().flat_map(|h| flat(h)).collect();
        let plan = |roots: &[Id]| m.graph.plan(roots);
        let bundle: Vec<Id> = [
            m.position.clone(),
            flat(&m.jacobian),
            hessians.clone(),
            vec![m.det_jjt, m.manipulability],
            m.gradient.clone(),
            flat(&m.hessian),
            flat(&m.null_basis),
        ]
        .concat();
        Self {
            position: plan(&m.position),
            jacobian: plan(&flat(&m.jacobian)),
            task_hessians: plan(&hessians),
            det_jjt: plan(&[m.det_jjt]),
            manipulability: plan(&[m.manipulability]),
            gradient: plan(&m.gradient),
            hessian: plan(&flat(&m.hessian)),
            null_basis: plan(&flat(&m.null_basis)),
            adjugate: plan(&flat(&m.adjugate)),
            constraint: plan(&[m.g.clone(), flat(&m.y)].concat()),
            curvature: plan(&flat(&m.curvature)),
            evaluate: plan(&bundle),
        }
    }
}

impl<const N: usize, const M: usize, const R: usize> Interpreted<N, M, R> {
    /// The arm, if the spec has N joints and M task coordinates and `params` has a
    /// value per parameter.
    ///
    /// # Example
    /// ```
    /// let d = nullspace_cli::description::parse("arm.toml",
    ///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
    /// use nullspace_cli::interpreted::Interpreted;
    /// assert!(Interpreted::<3, 2, 1>::new(&d.spec, vec![]).is_some());
    /// assert!(Interpreted::<4, 3, 1>::new(&d.spec, vec![]).is_none()); // not a pose arm
    /// ```
    pub fn new(spec: &ArmSpec, params: Vec<f64>) -> Option<Self> {
        if spec.n() != N || spec.m() != M || N != M + R || params.len() != spec.params.len() {
            return None;
        }
        let kinds = core::array::from_fn(|k| runtime_kind(spec.joints[k].kind));
        let model = Model::build(spec);
        let plans = Plans::new(&model);
        Some(Self {
            model,
            params,
            kinds,
            plans,
        })
    }

    /// Node values at q, computed for the nodes of `plan` only.
    fn values(&self, plan: &[Id], q: &SVector<f64, N>) -> Vec<f64> {
        let mut v = vec![f64::NAN; self.model.graph.len()];
        self.model
            .graph
            .eval_plan(plan, q.as_slice(), &self.params, &mut v);
        v
    }
}

/// The runtime's name for a joint kind of the spec.
pub(crate) fn runtime_kind(kind: SpecKind) -> JointKind {
    match kind {
        SpecKind::Revolute => JointKind::Revolute,
        SpecKind::Prismatic => JointKind::Prismatic,
    }
}

/// Reads the ids of a row-major matrix of the model.
fn mat<const A: usize, const B: usize>(v: &[f64], ids: &[Vec<Id>]) -> SMatrix<f64, A, B> {
    SMatrix::from_fn(|i, j| v[ids[i][j].0 as usize])
}

fn vector<const A: usize>(v: &[f64], ids: &[Id]) -> SVector<f64, A> {
    SVector::from_fn(|i, _| v[ids[i].0 as usize])
}

impl<const N: usize, const M: usize, const R: usize> PlanarArm<N, M, R> for Interpreted<N, M, R> {
    fn joint_kinds(&self) -> [JointKind; N] {
        self.kinds
    }
    fn position(&self, q: &SVector<f64, N>) -> SVector<f64, M> {
        vector(&self.values(&self.plans.position, q), &self.model.position)
    }
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, M, N> {
        mat(&self.values(&self.plans.jacobian, q), &self.model.jacobian)
    }
    fn task_hessians(&self, q: &SVector<f64, N>) -> [SMatrix<f64, N, N>; M] {
        let v = self.values(&self.plans.task_hessians, q);
        core::array::from_fn(|i| mat(&v, &self.model.task_hessians[i]))
    }
    fn det_jjt(&self, q: &SVector<f64, N>) -> f64 {
        self.values(&self.plans.det_jjt, q)[self.model.det_jjt.0 as usize]
    }
    fn manipulability(&self, q: &SVector<f64, N>) -> f64 {
        self.values(&self.plans.manipulability, q)[self.model.manipulability.0 as usize]
    }
    fn manipulability_gradient(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        vector(&self.values(&self.plans.gradient, q), &self.model.gradient)
    }
    fn manipulability_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        mat(&self.values(&self.plans.hessian, q), &self.model.hessian)
    }
    fn null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        mat(
            &self.values(&self.plans.null_basis, q),
            &self.model.null_basis,
        )
    }
    fn adjugate_null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        mat(&self.values(&self.plans.adjugate, q), &self.model.adjugate)
    }
    fn optimality_constraint(&self, q: &SVector<f64, N>) -> (SVector<f64, R>, SMatrix<f64, R, N>) {
        let v = self.values(&self.plans.constraint, q);
        (vector(&v, &self.model.g), mat(&v, &self.model.y))
    }
    fn adjugate_curvature(&self, q: &SVector<f64, N>) -> SMatrix<f64, R, R> {
        mat(
            &self.values(&self.plans.curvature, q),
            &self.model.curvature,
        )
    }
    fn evaluate(&self, q: &SVector<f64, N>) -> Evaluation<N, M, R> {
        let v = self.values(&self.plans.evaluate, q);
        let m = &self.model;
        Evaluation {
            position: vector(&v, &m.position),
            jacobian: mat(&v, &m.jacobian),
            task_hessians: core::array::from_fn(|i| mat(&v, &m.task_hessians[i])),
            det_jjt: v[m.det_jjt.0 as usize],
            manipulability: v[m.manipulability.0 as usize],
            manipulability_gradient: vector(&v, &m.gradient),
            manipulability_hessian: mat(&v, &m.hessian),
            null_basis: mat(&v, &m.null_basis),
        }
    }
}
