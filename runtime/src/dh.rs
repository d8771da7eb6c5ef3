//! `DhArm`: the runtime description of a planar arm, validated on construction.

#[cfg(feature = "std")]
use crate::Criterion;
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
    limits: [Option<(f64, f64)>; N],
    #[cfg(feature = "std")]
    criterion: Criterion,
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
        Ok(Self {
            task,
            joints,
            limits: [None; N],
            #[cfg(feature = "std")]
            criterion: Criterion::default(),
        })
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

impl<const N: usize, const M: usize, const R: usize> DhArm<N, M, R> {
    /// The same arm with joint limits (lo, hi) where given: what the joint-limit
    /// measures read and the safe layer checks.
    ///
    /// # Errors
    /// [`DhError::BadLimits`] for limits that are not finite with lo < hi, or a
    /// criterion error if the arm's criterion reads limits and none are left.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, DhError};
    /// assert!(DhArm::paper().with_limits([None, Some((-2.0, 2.0)), None]).is_ok());
    /// assert!(matches!(DhArm::paper().with_limits([Some((1.0, -1.0)), None, None]), Err(DhError::BadLimits { joint: 0, .. })));
    /// ```
    pub fn with_limits(mut self, limits: [Option<(f64, f64)>; N]) -> Result<Self, DhError> {
        crate::check_limits(&limits)?;
        self.limits = limits;
        #[cfg(feature = "std")]
        self.criterion.check(N, &self.limits, 0)?;
        Ok(self)
    }

    /// Each joint's limits, where it has some.
    pub fn limits(&self) -> &[Option<(f64, f64)>; N] {
        &self.limits
    }

    /// The same arm maximising `criterion` instead of the manipulability: every
    /// quantity built on H (∇H, ∇²H, g, y, λ, ZᵀBZ) and every analysis follow it.
    ///
    /// # Errors
    /// What [`Criterion::check`] finds: a joint index ≥ N, a parameter (bind them
    /// first with [`Criterion::bind`]), a constant that is not finite, a joint-limit
    /// measure on an arm without limits.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Criterion, DhArm, DhError, Measure, PlanarArm};
    /// let c = Criterion::Measure(Measure::Manipulability) - Criterion::Const(0.1) * Criterion::Joint(2).powi(2);
    /// let arm = DhArm::paper().with_criterion(c).unwrap();
    /// let q = [0.3, 1.2, -0.7].into();
    /// assert!((arm.criterion(&q) - (arm.manipulability(&q) - 0.1 * 0.49)).abs() < 1e-12);
    /// assert!(matches!(DhArm::paper().with_criterion(Criterion::Joint(5)), Err(DhError::CriterionJoint { .. })));
    /// ```
    #[cfg(feature = "std")]
    pub fn with_criterion(mut self, criterion: Criterion) -> Result<Self, DhError> {
        criterion.check(N, &self.limits, 0)?;
        self.criterion = criterion;
        Ok(self)
    }

    /// The criterion H(θ) the arm maximises.
    #[cfg(feature = "std")]
    pub fn criterion_expr(&self) -> &Criterion {
        &self.criterion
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
            limits: [None; 3],
            #[cfg(feature = "std")]
            criterion: Criterion::default(),
        }
    }
}
