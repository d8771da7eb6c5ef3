//! `DhArm`: the runtime description of a planar arm, validated on construction.

use thiserror::Error;

use crate::Dims;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, JointKind, PlanarArm};
/// assert_eq!(DhArm::paper().joint_kinds(), [JointKind::Revolute; 3]);
/// ```
pub enum JointKind {
    /// The joint variable adds to the link's angle; `theta` is a constant offset \[rad\].
    Revolute,
    /// The joint variable adds to the link's length; `theta` is its fixed angle \[rad\].
    Prismatic,
}

/// One planar Denavit–Hartenberg joint and the link after it.
///
/// # Example
/// ```
/// use nullspace_runtime::Joint;
/// let j = Joint::revolute(2.5).with_theta(0.1);
/// assert_eq!(j.a, 2.5);
/// assert_eq!(j.theta, 0.1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Link length a \[m\] (for a prismatic joint, its length at zero extension).
    pub a: f64,
    /// Constant angle offset (revolute) or fixed angle (prismatic) \[rad\], relative to the previous link.
    pub theta: f64,
}

impl Joint {
    /// A revolute joint with link length `a` and no offset.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Joint, JointKind};
    /// let j = Joint::revolute(2.5);
    /// assert_eq!((j.kind, j.a, j.theta), (JointKind::Revolute, 2.5, 0.0));
    /// ```
    pub const fn revolute(a: f64) -> Self {
        Self {
            kind: JointKind::Revolute,
            a,
            theta: 0.0,
        }
    }

    /// A prismatic joint with length `a` at zero extension, along the previous link.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Joint, JointKind};
    /// assert_eq!(Joint::prismatic(0.5).kind, JointKind::Prismatic);
    /// ```
    pub const fn prismatic(a: f64) -> Self {
        Self {
            kind: JointKind::Prismatic,
            a,
            theta: 0.0,
        }
    }

    /// The same joint with angle offset (revolute) or fixed angle (prismatic) `theta`.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::Joint;
    /// assert_eq!(Joint::revolute(1.0).with_theta(0.3).theta, 0.3);
    /// ```
    pub const fn with_theta(self, theta: f64) -> Self {
        Self { theta, ..self }
    }
}

/// What the end effector must do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Task};
/// assert_eq!(DhArm::paper().task(), Task::Position);
/// ```
pub enum Task {
    /// Position (x, y): M = 2.
    Position,
    /// Position and orientation (x, y, φ): M = 3.
    Pose,
}

impl Task {
    /// The number of task coordinates M.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::Task;
    /// assert_eq!((Task::Position.dim(), Task::Pose.dim()), (2, 3));
    /// ```
    pub const fn dim(self) -> usize {
        match self {
            Task::Position => 2,
            Task::Pose => 3,
        }
    }
}

/// Why a [`DhArm`] description was rejected.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, DhError, Joint, Task};
/// let e = DhArm::<3, 2, 1>::new(Task::Position, [Joint::revolute(f64::NAN), Joint::revolute(1.0), Joint::revolute(1.0)]);
/// assert!(matches!(e, Err(DhError::NonFiniteLength { joint: 0, .. })));
/// ```
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum DhError {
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
    /// The task's dimension is not the `M` of the arm's type.
    #[error("task {task:?} has {required} coordinates but the arm type has M = {m}")]
    TaskDimension {
        /// The task given.
        task: Task,
        /// Its number of coordinates.
        required: usize,
        /// The `M` of `DhArm<N, M, R>`.
        m: usize,
    },
    /// A pose task with only prismatic joints can never turn the end effector.
    #[error("a pose task needs at least one revolute joint: orientation is otherwise fixed")]
    OrientationUncontrolled,
}

/// The runtime description of a planar arm: N joints, base to tip, and a task of M coordinates.
///
/// It implements [`PlanarArm`](crate::PlanarArm) with forward-mode dual numbers
/// (see [`reference`](crate::reference)), which makes it the yardstick generated code is checked against.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, PlanarArm, Task};
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [
///     Joint::revolute(1.0),
///     Joint::prismatic(0.5).with_theta(0.3),
///     Joint::revolute(1.0),
///     Joint::revolute(0.5),
/// ]).unwrap();
/// assert!(arm.manipulability(&[0.1, 0.2, 0.3, 0.4].into()) > 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DhArm<const N: usize, const M: usize, const R: usize> {
    task: Task,
    joints: [Joint; N],
}

impl<const N: usize, const M: usize, const R: usize> DhArm<N, M, R> {
    /// Validates and builds an arm. Dimensions are checked at compile time; values here.
    ///
    /// # Errors
    /// [`DhError`]: non-finite lengths or angles, a task whose dimension is not `M`,
    /// or a pose task without a revolute joint.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, DhError, Joint, Task};
    /// let arm = DhArm::<3, 2, 1>::new(Task::Position, [Joint::revolute(1.0); 3]).unwrap();
    /// assert_eq!(arm.joints().len(), 3);
    /// // A pose task on an M = 2 arm type is refused.
    /// assert!(matches!(
    ///     DhArm::<3, 2, 1>::new(Task::Pose, [Joint::revolute(1.0); 3]),
    ///     Err(DhError::TaskDimension { .. })
    /// ));
    /// ```
    pub fn new(task: Task, joints: [Joint; N]) -> Result<Self, DhError> {
        let () = Dims::<N, M, R>::CHECK;
        if task.dim() != M {
            return Err(DhError::TaskDimension {
                task,
                required: task.dim(),
                m: M,
            });
        }
        for (i, j) in joints.iter().enumerate() {
            if !j.a.is_finite() {
                return Err(DhError::NonFiniteLength {
                    joint: i,
                    value: j.a,
                });
            }
            if !j.theta.is_finite() {
                return Err(DhError::NonFiniteAngle {
                    joint: i,
                    value: j.theta,
                });
            }
        }
        if task == Task::Pose && joints.iter().all(|j| j.kind == JointKind::Prismatic) {
            return Err(DhError::OrientationUncontrolled);
        }
        Ok(Self { task, joints })
    }

    /// The task.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Task};
    /// assert_eq!(DhArm::paper().task(), Task::Position);
    /// ```
    pub fn task(&self) -> Task {
        self.task
    }

    /// The joints, base to tip.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// let a: Vec<f64> = DhArm::paper().joints().iter().map(|j| j.a).collect();
    /// assert_eq!(a, [3.0, 2.5, 2.0]);
    /// ```
    pub fn joints(&self) -> &[Joint; N] {
        &self.joints
    }
}

impl DhArm<3, 2, 1> {
    /// The arm of the paper's Section IV: three revolute links a = (3, 2.5, 2), position task.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm};
    /// let x = DhArm::paper().position(&[0.0, 0.0, 0.0].into());
    /// assert_eq!(x[0], 7.5);
    /// ```
    pub fn paper() -> Self {
        Self {
            task: Task::Position,
            joints: [
                Joint::revolute(3.0),
                Joint::revolute(2.5),
                Joint::revolute(2.0),
            ],
        }
    }
}
