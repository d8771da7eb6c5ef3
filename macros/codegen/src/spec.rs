//! The validated arm description the model is built from; free of syn, so the
//! derive and other front ends (a TOML file, say) share it.

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// The joint variable adds to the angle.
    Revolute,
    /// The joint variable adds to the link length.
    Prismatic,
}

/// What the end effector must do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// (x, y): m = 2.
    Position,
    /// (x, y, φ): m = 3.
    Pose,
}

impl Task {
    /// The number of task coordinates m.
    pub fn dim(self) -> usize {
        match self {
            Task::Position => 2,
            Task::Pose => 3,
        }
    }
}

/// A link length or angle: folded into the code, or read at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A literal, folded at compile time.
    Const(f64),
    /// Runtime parameter k (the k-th entry of [`ArmSpec::params`]).
    Param(u16),
}

/// One joint of the spec.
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
pub const MAX_JOINTS: usize = 16;

impl ArmSpec {
    /// n.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// m.
    pub fn m(&self) -> usize {
        self.task.dim()
    }

    /// r = n − m.
    pub fn r(&self) -> usize {
        self.n() - self.m()
    }
}
