//! The validated arm description the model is built from: the shared vocabulary of
//! `nullspace-core` with values to compile ([`Value`]), free of syn, so the derive and
//! other front ends (a TOML file, say) share it.

pub use nullspace_core::{
    BinOp, Criterion, DhError, Function, JointKind, MAX_JOINTS, Measure, Task, Value, check,
    check_limits,
};

/// One joint of a spec: its values literals or parameters.
pub type JointSpec = nullspace_core::Joint<Value>;

/// A validated description: it passed [`check`], and every
/// [`Value::Param`] indexes [`ArmSpec::params`].
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Pose, joints: vec![joint(3.0), joint(2.5), joint(2.0), joint(1.0)], params: vec![], criterion: Default::default(), limits: vec![] };
/// assert_eq!((spec.n(), spec.m(), spec.r()), (4, 3, 1));
/// assert_eq!(nullspace_codegen::spec::validate(&spec), Ok(()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ArmSpec {
    /// The task.
    pub task: Task,
    /// Base to tip.
    pub joints: Vec<JointSpec>,
    /// Names of the runtime parameters, in index order.
    pub params: Vec<String>,
    /// The criterion H(θ) to maximise (manipulability by default).
    pub criterion: Criterion,
    /// Each joint's limits (lo, hi), where given; empty for none at all.
    pub limits: Vec<Option<(f64, f64)>>,
}

impl ArmSpec {
    /// The spec of these joints, literal values only: the manipulability as criterion,
    /// no limits, no parameters (set the fields for more).
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, Task};
    /// use nullspace_core::Joint;
    /// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0), Joint::prismatic(0.5), Joint::revolute(0.8)]);
    /// assert_eq!((spec.n(), spec.r(), spec.criterion.is_default()), (3, 1, true));
    /// ```
    pub fn of_joints(task: Task, joints: &[nullspace_core::Joint]) -> Self {
        Self {
            task,
            joints: joints.iter().map(|j| j.map(Value::Const)).collect(),
            params: Vec::new(),
            criterion: Criterion::default(),
            limits: Vec::new(),
        }
    }

    /// n, the number of joints.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// m, the number of task coordinates.
    pub fn m(&self) -> usize {
        self.task.dim()
    }

    /// r = n − m, the redundancy.
    pub fn r(&self) -> usize {
        self.n() - self.m()
    }
}

/// Every rule of [`check`] on a spec.
///
/// # Errors
/// The first [`DhError`].
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, DhError, JointKind, JointSpec, Task, Value, validate};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a, theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(Value::Const(1.0)), joint(Value::Param(0))], params: vec!["l2".into()], criterion: Default::default(), limits: vec![] };
/// assert_eq!(validate(&spec), Err(DhError::NotRedundant { task: Task::Position, joints: 2 }));
/// ```
pub fn validate(spec: &ArmSpec) -> Result<(), DhError> {
    nullspace_core::validate(spec.task, &spec.joints)?;
    spec.criterion
        .check(spec.n(), &spec.limits, spec.params.len())
}

impl ArmSpec {
    /// Joint `k`'s limits, if it has some.
    pub fn limit(&self, k: usize) -> Option<(f64, f64)> {
        self.limits.get(k).copied().flatten()
    }
}
