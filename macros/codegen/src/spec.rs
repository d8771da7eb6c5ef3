//! The validated arm description the model is built from; free of syn, so the
//! derive and other front ends (a TOML file, say) share it.

/// How a joint moves.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
/// assert!(spec.joints.iter().all(|j| j.kind == JointKind::Revolute));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// The joint variable adds to the angle.
    Revolute,
    /// The joint variable adds to the link length.
    Prismatic,
}

/// What the end effector must do.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
/// assert_eq!(spec.task, Task::Position);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// (x, y): m = 2.
    Position,
    /// (x, y, φ): m = 3.
    Pose,
}

impl Task {
    /// The number of task coordinates m.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::Task;
    /// assert_eq!(Task::Pose.dim(), 3);
    /// ```
    pub fn dim(self) -> usize {
        match self {
            Task::Position => 2,
            Task::Pose => 3,
        }
    }
}

/// A link length or angle: folded into the code, or read at run time.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::Value;
/// let (a, b) = (Value::Const(2.5), Value::Param(0));
/// assert_ne!(a, b);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A literal, folded at compile time.
    Const(f64),
    /// Runtime parameter k (the k-th entry of [`ArmSpec::params`]).
    Param(u16),
}

/// One joint of the spec.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{JointKind, JointSpec, Value};
/// let j = JointSpec { kind: JointKind::Prismatic, a: Value::Param(0), theta: Value::Const(0.3) };
/// assert_eq!(j.a, Value::Param(0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointSpec {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Link length a.
    pub a: Value,
    /// Offset (revolute) or fixed angle (prismatic).
    pub theta: Value,
}

/// A validated description: n = `joints.len()` > m, every value finite.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
/// assert_eq!((spec.n(), spec.m(), spec.r()), (3, 2, 1));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ArmSpec {
    /// The task.
    pub task: Task,
    /// Base to tip.
    pub joints: Vec<JointSpec>,
    /// Names of the runtime parameters, in index order.
    pub params: Vec<String>,
}

/// The largest number of joints the generator accepts.
///
/// The bundle's size grows like n³ (∇²H); at 16 joints the generated code has
/// tens of thousands of operations, past which compile times stop being reasonable
/// and joint dependency sets no longer fit the 64-bit masks with room to spare.
///
/// # Example
/// ```
/// assert_eq!(nullspace_codegen::spec::MAX_JOINTS, 16);
/// ```
pub const MAX_JOINTS: usize = 16;

impl ArmSpec {
    /// n.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
    /// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
    /// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
    /// assert_eq!(spec.n(), 3);
    /// ```
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// m.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
    /// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
    /// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
    /// assert_eq!(spec.m(), 2);
    /// ```
    pub fn m(&self) -> usize {
        self.task.dim()
    }

    /// r = n − m.
    ///
    /// # Example
    /// ```
    /// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
    /// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
    /// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![] };
    /// assert_eq!(spec.r(), 1);
    /// ```
    pub fn r(&self) -> usize {
        self.n() - self.m()
    }
}
