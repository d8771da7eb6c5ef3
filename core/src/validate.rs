//! The rules an arm description must satisfy, written once. The derive maps each
//! [`DhError`] to the span of the token at fault, the TOML reader to a line and
//! column, and `DhArm::new` returns it as is.

use thiserror::Error;

use crate::{Joint, JointKind, MAX_JOINTS, Task, Value};

/// Why an arm description was rejected.
///
/// Joints are numbered from 0 at the base; each front end points at the joint (or
/// the task) a variant names.
///
/// # Example
/// ```
/// use nullspace_core::{DhError, Joint, Task, validate};
/// let e = validate(Task::Position, &[Joint::revolute(f64::NAN), Joint::revolute(1.0), Joint::revolute(1.0)]);
/// assert!(matches!(e, Err(DhError::NonFiniteLength { joint: 0, .. })));
/// assert_eq!(e.unwrap_err().to_string(), "joint 0: link length a = NaN is not finite");
/// ```
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum DhError {
    /// No joints at all.
    #[error("an arm needs joints: describe each one, base to tip")]
    NoJoints,
    /// n ≤ m: the arm is not redundant for its task.
    #[error(
        "a {task} task has {} coordinates, so the arm needs at least {} joints to be redundant: found {joints}",
        task.dim(),
        task.dim() + 1
    )]
    NotRedundant {
        /// The task.
        task: Task,
        /// How many joints were given.
        joints: usize,
    },
    /// More than [`MAX_JOINTS`].
    #[error(
        "at most {MAX_JOINTS} joints are supported (found {joints}): the generated code grows like n³, and its compile time with it"
    )]
    TooManyJoints {
        /// How many joints were given.
        joints: usize,
    },
    /// A link length was NaN or infinite.
    #[error("joint {joint}: link length a = {value} is not finite")]
    NonFiniteLength {
        /// Index of the joint, base = 0.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// An angle offset was NaN or infinite.
    #[error("joint {joint}: theta = {value} is not finite")]
    NonFiniteAngle {
        /// Index of the joint, base = 0.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// A pose task with only prismatic joints can never turn the end effector.
    #[error(
        "a pose task needs at least one revolute joint: with prismatic joints only, the orientation never changes"
    )]
    OrientationUncontrolled,
    /// The task's dimension is not the `M` of the arm's type (`DhArm<N, M, R>`).
    #[error("task {task} has {required} coordinates but the arm type has M = {m}")]
    TaskDimension {
        /// The task given.
        task: Task,
        /// Its number of coordinates.
        required: usize,
        /// The `M` of the type.
        m: usize,
    },
}

/// A value whose number may be known now: every `f64`, and a [`Value::Const`].
///
/// # Example
/// ```
/// use nullspace_core::{Literal, Value};
/// assert_eq!((2.5f64.literal(), Value::Param(3).literal()), (Some(2.5), None));
/// ```
pub trait Literal: Copy {
    /// The number, if known before run time.
    fn literal(&self) -> Option<f64>;
}

impl Literal for f64 {
    fn literal(&self) -> Option<f64> {
        Some(*self)
    }
}

impl Literal for Value {
    fn literal(&self) -> Option<f64> {
        match *self {
            Value::Const(c) => Some(c),
            Value::Param(_) => None,
        }
    }
}

/// Every rule, each violation reported to `report`: at least m + 1 and at most
/// [`MAX_JOINTS`] joints, finite literals, and a revolute joint for a pose task.
/// Values read at run time are checked where they are read.
///
/// # Example
/// ```
/// use nullspace_core::{DhError, Joint, Task, check};
/// let arm = [Joint::prismatic(f64::INFINITY), Joint::prismatic(1.0).with_theta(f64::NAN)];
/// let mut errors = Vec::new();
/// check(Task::Pose, &arm, |e| errors.push(e));
/// assert_eq!(errors.len(), 4); // not redundant, two non-finite values, no revolute joint
/// assert_eq!(errors[0], DhError::NotRedundant { task: Task::Pose, joints: 2 });
/// ```
pub fn check<V: Literal>(task: Task, joints: &[Joint<V>], mut report: impl FnMut(DhError)) {
    let n = joints.len();
    if n == 0 {
        report(DhError::NoJoints);
    } else if n <= task.dim() {
        report(DhError::NotRedundant { task, joints: n });
    } else if n > MAX_JOINTS {
        report(DhError::TooManyJoints { joints: n });
    }
    for (joint, j) in joints.iter().enumerate() {
        if let Some(value) = j.a.literal().filter(|v| !v.is_finite()) {
            report(DhError::NonFiniteLength { joint, value });
        }
        if let Some(value) = j.theta.literal().filter(|v| !v.is_finite()) {
            report(DhError::NonFiniteAngle { joint, value });
        }
    }
    if task == Task::Pose && n > 0 && joints.iter().all(|j| j.kind == JointKind::Prismatic) {
        report(DhError::OrientationUncontrolled);
    }
}

/// [`check`], stopping at the first violation.
///
/// # Errors
/// The first [`DhError`] in [`check`]'s order.
///
/// # Example
/// ```
/// use nullspace_core::{DhError, Joint, Task, validate};
/// let two = [Joint::revolute(1.0); 2];
/// assert_eq!(validate(Task::Position, &two), Err(DhError::NotRedundant { task: Task::Position, joints: 2 }));
/// assert_eq!(validate(Task::Position, &[Joint::revolute(1.0); 3]), Ok(()));
/// ```
pub fn validate<V: Literal>(task: Task, joints: &[Joint<V>]) -> Result<(), DhError> {
    let mut first = None;
    check(task, joints, |e| {
        first.get_or_insert(e);
    });
    first.map_or(Ok(()), Err)
}
