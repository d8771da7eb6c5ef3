//! `DhArm`: the runtime description of a planar arm, validated on construction.

use crate::{DhError, Dims, Joint, Task};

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
    /// [`DhError`]: a task whose dimension is not `M`, or any rule of
    /// [`validate`](crate::validate) (non-finite lengths or angles, a pose task without
    /// a revolute joint).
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
        crate::validate(task, &joints)?;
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
