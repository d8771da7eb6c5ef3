//! An arm known only at run time, evaluated by interpreting the codegen's symbolic
//! model: the very expressions `#[derive(PlanarArm)]` emits, without compiling them.

use nullspace_codegen::model::Model;
use nullspace_codegen::spec::{ArmSpec, Value};
use nullspace_codegen::sym::Id;

use crate::tape::Tape;
use nullspace_runtime::{
    DhArm, DhError, Evaluation, Joint, JointKind, PlanarArm, Quantity, SMatrix, SVector, ToDhArm,
};

thread_local! {
    /// Node values, one buffer per thread (see [`Interpreted::with_values`]).
    static SCRATCH: core::cell::RefCell<Vec<f64>> = const { core::cell::RefCell::new(Vec::new()) };
}

/// The model of a spec with its parameter values, as a [`PlanarArm`].
///
/// # Example
/// ```
/// use nullspace_codegen::spec::ArmSpec;
/// use nullspace_interp::Interpreted;
/// use nullspace_runtime::{Joint, PlanarArm, SVector, Task};
/// let arm = Interpreted::<3, 2, 1>::new(&ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 3]), vec![]).unwrap();
/// let x = arm.position(&SVector::from([0.0, 0.0, 0.0]));
/// assert!((x[0] - 3.0).abs() < 1e-15);
/// ```
#[derive(Clone)]
pub struct Interpreted<const N: usize, const M: usize, const R: usize> {
    pub(crate) model: Model,
    pub(crate) params: Vec<f64>,
    pub(crate) kinds: [JointKind; N],
    /// The expressions of each quantity, by [`Quantity::index`].
    roots: Vec<Vec<Id>>,
    /// For each quantity, the nodes its method's outputs depend on: a call evaluates
    /// only those (J alone needs a small part of a graph that also holds ∇²H and ZᵀBZ).
    plans: Vec<Tape>,
    /// The same for `evaluate`.
    bundle: Tape,
    /// The description with its parameters' values, as the runtime's reference takes it.
    design: Result<DhArm<N, M, R>, DhError>,
    /// Each joint's limits.
    limits: [Option<(f64, f64)>; N],
    /// Whether the criterion is the manipulability (a certificate then proves D's points).
    pub(crate) default_criterion: bool,
    /// The tapes a certificate runs, built on first use.
    pub(crate) enclosing: std::sync::OnceLock<crate::enclose::Tapes>,
}

impl<const N: usize, const M: usize, const R: usize> Interpreted<N, M, R> {
    /// The arm, if the spec has N joints and M task coordinates and `params` has a
    /// value per parameter.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::ArmSpec;
    /// use nullspace_interp::Interpreted;
    /// use nullspace_runtime::{Joint, Task};
    /// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 3]);
    /// assert!(Interpreted::<3, 2, 1>::new(&spec, vec![]).is_some());
    /// assert!(Interpreted::<4, 3, 1>::new(&spec, vec![]).is_none()); // not a pose arm
    /// ```
    pub fn new(spec: &ArmSpec, params: Vec<f64>) -> Option<Self> {
        if spec.n() != N || spec.m() != M || N != M + R || params.len() != spec.params.len() {
            return None;
        }
        let kinds = core::array::from_fn(|k| spec.joints[k].kind);
        let model = Model::build(spec);
        let roots: Vec<Vec<Id>> = Quantity::ALL.iter().map(|&q| model.roots(q)).collect();
        let mut plans = vec![Tape::default(); Quantity::ALL.len()];
        for qs in Quantity::methods() {
            let all: Vec<Id> = qs.iter().flat_map(|q| roots[q.index()].clone()).collect();
            let plan = Tape::new(&model.graph, &model.graph.plan(&all));
            for q in qs {
                plans[q.index()] = plan.clone();
            }
        }
        let in_bundle: Vec<Id> = Quantity::ALL
            .iter()
            .filter(|q| q.in_bundle())
            .flat_map(|q| roots[q.index()].clone())
            .collect();
        let bundle = Tape::new(&model.graph, &model.graph.plan(&in_bundle));
        let value = |v: Value| match v {
            Value::Const(c) => c,
            Value::Param(k) => params[usize::from(k)],
        };
        let joints: [Joint; N] = core::array::from_fn(|k| spec.joints[k].map(value));
        let limits: [Option<(f64, f64)>; N] = core::array::from_fn(|k| spec.limit(k));
        let design = DhArm::new(spec.task, joints)
            .and_then(|a| a.with_limits(limits))
            .and_then(|a| a.with_criterion(spec.criterion.bind(&params)));
        Some(Self {
            default_criterion: spec.criterion.is_default(),
            enclosing: std::sync::OnceLock::new(),
            design,
            limits,
            model,
            params,
            kinds,
            roots,
            plans,
            bundle,
        })
    }

    /// `read` of the node values at q, computed for the nodes of `plan` only, in this
    /// thread's buffer: a call allocates nothing, so that many threads
    /// evaluating at once do not contend for the allocator.
    fn with_values<T>(
        &self,
        plan: &Tape,
        q: &SVector<f64, N>,
        read: impl FnOnce(&[f64]) -> T,
    ) -> T {
        SCRATCH.with_borrow_mut(|v| {
            let len = self.model.graph.len();
            // A plan holds every node its outputs need (tape.rs's test), so the other
            // entries are never read; refilling them costs more than a small plan's run
            // (6.6% of a 6R study). With debug assertions they are NaN at every call, so
            // that a node missing from a plan reads as NaN in the tests.
            if cfg!(debug_assertions) || v.len() < len {
                v.clear();
                v.resize(len, f64::NAN);
            }
            let v = &mut v[..len];
            plan.run::<f64>(q.as_slice(), &self.params, v);
            read(v)
        })
    }

    /// Quantity `which` at `q` with the derivative of each entry with respect to
    /// parameter `param` (in `spec.params` order) at fixed θ: `(value, ∂/∂p)` per entry,
    /// row-major. One forward pass of the quantity's plan in num-dual's `Dual64`, the
    /// parameter seeded; what the design gradients of `optimize` are made of.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, Value};
    /// use nullspace_interp::Interpreted;
    /// use nullspace_runtime::{Joint, Quantity, SVector, Task};
    /// let mut spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 3]);
    /// spec.params = vec!["l3".into()];
    /// spec.joints[2].a = Value::Param(0);
    /// let arm = Interpreted::<3, 2, 1>::new(&spec, vec![2.0]).unwrap();
    /// // x = cos θ1 + cos(θ1+θ2) + l3 cos(θ1+θ2+θ3): ∂x/∂l3 = cos(θ1+θ2+θ3)
    /// let q = SVector::from([0.1, 0.2, 0.3]);
    /// let x = arm.parameter_derivative(Quantity::Position, &q, 0);
    /// assert!((x[0].1 - 0.6f64.cos()).abs() < 1e-15);
    /// // H against central differences in l3
    /// let h = |l3: f64| {
    ///     let a = Interpreted::<3, 2, 1>::new(&spec, vec![l3]).unwrap();
    ///     nullspace_runtime::PlanarArm::criterion(&a, &q)
    /// };
    /// let dh = arm.parameter_derivative(Quantity::Criterion, &q, 0)[0].1;
    /// assert!((dh - (h(2.0 + 1e-6) - h(2.0 - 1e-6)) / 2e-6).abs() < 1e-8 * dh.abs());
    /// ```
    pub fn parameter_derivative(
        &self,
        which: Quantity,
        q: &SVector<f64, N>,
        param: usize,
    ) -> Vec<(f64, f64)> {
        use nullspace_runtime::num_dual::Dual64;
        let vars: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
        let mut v = vec![Dual64::from_re(f64::NAN); self.model.graph.len()];
        let value = |k: usize| {
            let p = Dual64::from_re(self.params[k]);
            if k == param { p.derivative() } else { p }
        };
        self.plans[which.index()].run_with(&vars, value, &mut v);
        self.roots[which.index()]
            .iter()
            .map(|id| {
                let d = v[id.0 as usize];
                (d.re, d.eps)
            })
            .collect()
    }

    /// The `A`×`B` matrix (row-major entries) of quantity `which` among node values `v`.
    fn read<const A: usize, const B: usize>(
        &self,
        v: &[f64],
        which: Quantity,
    ) -> SMatrix<f64, A, B> {
        let ids = &self.roots[which.index()];
        SMatrix::from_fn(|i, j| v[ids[i * B + j].0 as usize])
    }

    /// One quantity at q, evaluating what its method needs.
    fn get<const A: usize, const B: usize>(
        &self,
        which: Quantity,
        q: &SVector<f64, N>,
    ) -> SMatrix<f64, A, B> {
        self.with_values(&self.plans[which.index()], q, |v| self.read(v, which))
    }

    fn hessians(&self, v: &[f64]) -> [SMatrix<f64, N, N>; M] {
        let ids = &self.roots[Quantity::TaskHessians.index()];
        core::array::from_fn(|k| SMatrix::from_fn(|i, j| v[ids[(k * N + i) * N + j].0 as usize]))
    }
}

/// The same description as the runtime's reference: what figures draw the arm from.
impl<const N: usize, const M: usize, const R: usize> ToDhArm<N, M, R> for Interpreted<N, M, R> {
    fn to_dh_arm(&self) -> Result<DhArm<N, M, R>, DhError> {
        self.design.clone()
    }
}

impl<const N: usize, const M: usize, const R: usize> PlanarArm<N, M, R> for Interpreted<N, M, R> {
    fn joint_kinds(&self) -> [JointKind; N] {
        self.kinds
    }
    fn position(&self, q: &SVector<f64, N>) -> SVector<f64, M> {
        self.get(Quantity::Position, q)
    }
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, M, N> {
        self.get(Quantity::Jacobian, q)
    }
    fn task_hessians(&self, q: &SVector<f64, N>) -> [SMatrix<f64, N, N>; M] {
        self.with_values(&self.plans[Quantity::TaskHessians.index()], q, |v| {
            self.hessians(v)
        })
    }
    fn det_jjt(&self, q: &SVector<f64, N>) -> f64 {
        self.get::<1, 1>(Quantity::DetJjt, q)[0]
    }
    fn manipulability(&self, q: &SVector<f64, N>) -> f64 {
        self.get::<1, 1>(Quantity::Manipulability, q)[0]
    }
    fn manipulability_gradient(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.get(Quantity::ManipulabilityGradient, q)
    }
    fn manipulability_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.get(Quantity::ManipulabilityHessian, q)
    }
    fn criterion(&self, q: &SVector<f64, N>) -> f64 {
        self.get::<1, 1>(Quantity::Criterion, q)[0]
    }
    fn criterion_gradient(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.get(Quantity::CriterionGradient, q)
    }
    fn criterion_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.get(Quantity::CriterionHessian, q)
    }
    fn joint_limits(&self) -> [Option<(f64, f64)>; N] {
        self.limits
    }
    fn null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        self.get(Quantity::NullBasis, q)
    }
    fn adjugate_null_basis(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, R> {
        self.get(Quantity::AdjugateNullBasis, q)
    }
    fn optimality_constraint(&self, q: &SVector<f64, N>) -> (SVector<f64, R>, SMatrix<f64, R, N>) {
        self.with_values(
            &self.plans[Quantity::OptimalityConstraint.index()],
            q,
            |v| {
                (
                    self.read(v, Quantity::OptimalityConstraint),
                    self.read(v, Quantity::ConstraintJacobian),
                )
            },
        )
    }
    fn adjugate_reduced_hessian(&self, q: &SVector<f64, N>) -> SMatrix<f64, R, R> {
        self.get(Quantity::AdjugateReducedHessian, q)
    }
    fn evaluate(&self, q: &SVector<f64, N>) -> Evaluation<N, M, R> {
        self.with_values(&self.bundle, q, |v| Evaluation {
            position: self.read(v, Quantity::Position),
            jacobian: self.read(v, Quantity::Jacobian),
            task_hessians: self.hessians(v),
            det_jjt: self.read::<1, 1>(v, Quantity::DetJjt)[0],
            manipulability: self.read::<1, 1>(v, Quantity::Manipulability)[0],
            manipulability_gradient: self.read(v, Quantity::ManipulabilityGradient),
            manipulability_hessian: self.read(v, Quantity::ManipulabilityHessian),
            criterion: self.read::<1, 1>(v, Quantity::Criterion)[0],
            criterion_gradient: self.read(v, Quantity::CriterionGradient),
            criterion_hessian: self.read(v, Quantity::CriterionHessian),
            null_basis: self.read(v, Quantity::NullBasis),
        })
    }
}
