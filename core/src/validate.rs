//! The rules an arm description must satisfy, written once. The derive maps each
//! [`DhError`] to the span of the token at fault, the TOML reader to a line and
//! column, and `DhArm::new` returns it as is.

use thiserror::Error;

use crate::{Joint, JointKind, MAX_JOINTS, Measure, Task, Value};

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
    /// A joint's limits are not finite with lo < hi.
    #[error("joint {joint}: limits ({lo}, {hi}) must be finite with lo < hi")]
    BadLimits {
        /// Index of the joint, base = 0.
        joint: usize,
        /// The lower limit given.
        lo: f64,
        /// The upper limit given.
        hi: f64,
    },
    /// A criterion reads joint limits but no joint has any.
    #[error(
        "the criterion `{measure}` needs limits on at least one joint: give limits (lo, hi) to the joints it should keep away from them"
    )]
    NoLimits {
        /// The measure that reads them.
        measure: Measure,
    },
    /// A criterion names a joint coordinate the arm does not have.
    #[error("the criterion reads q[{joint}] but the arm has {joints} joints (q[0] to q[{}])", joints - 1)]
    CriterionJoint {
        /// The index written.
        joint: usize,
        /// n.
        joints: usize,
    },
    /// A criterion names a parameter the arm does not have.
    #[error("the criterion reads parameter {index}, which the arm does not have")]
    CriterionParam {
        /// The index.
        index: usize,
    },
    /// A criterion's constant is NaN or infinite.
    #[error("the criterion has the constant {value}, which is not finite")]
    CriterionConstant {
        /// The constant.
        value: f64,
    },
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

/// Every limit finite with lo < hi.
///
/// # Errors
/// [`DhError::BadLimits`] for the first joint whose limits are not.
///
/// # Example
/// ```
/// use nullspace_core::{DhError, check_limits};
/// assert_eq!(check_limits(&[Some((-1.0, 1.0)), None]), Ok(()));
/// assert_eq!(check_limits(&[Some((1.0, 1.0))]), Err(DhError::BadLimits { joint: 0, lo: 1.0, hi: 1.0 }));
/// ```
pub fn check_limits(limits: &[Option<(f64, f64)>]) -> Result<(), DhError> {
    for (joint, l) in limits.iter().enumerate() {
        if let Some((lo, hi)) = *l
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(DhError::BadLimits { joint, lo, hi });
        }
    }
    Ok(())
}
