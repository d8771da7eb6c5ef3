//! Runtime of **nullspace**: the [`PlanarArm`] trait that generated solvers implement,
//! the num-dual reference [`DhArm`], the optimality quantities at one configuration, the
//! safe layer and one step of the extended Jacobian method. The analysis over whole
//! manifolds and paths is the `nullspace-analysis` crate; figures are `nullspace-plot`.
//!
//! The quantities follow *On the Singularities of Optimality Constraint-based Resolved
//! Motion Methods for a Redundant Manipulator*; equation numbers in the docs are the paper's.
//! See `docs/theory.md` for the map from each equation to the item implementing it.
//!
//! # Example
//! ```
//! use nullspace_runtime::{DhArm, Extremum, NullBasis, SafeArm, Tolerances};
//! let arm = DhArm::paper();
//! let o = arm
//!     .try_optimality(&[0.0, 1.2, 0.8].into(), NullBasis::Unit, &Tolerances::default())
//!     .unwrap();
//! assert!(o.reduced_hessian[(0, 0)].is_finite());
//! # let _ = Extremum::Maximum;
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod arm;
#[cfg(feature = "parallel")]
mod batch;
#[cfg(feature = "std")]
mod compare;
mod dh;
mod enclose;
mod interval;
#[cfg(feature = "std")]
pub mod io;
mod jet;
pub mod lanes;
pub mod linalg;
mod math;
pub mod minors;
pub mod null_basis;
mod optimality;
#[cfg(feature = "parallel")]
pub mod parallel;
mod real;
#[cfg(feature = "std")]
pub mod reference;
mod safe;
mod sincos;
mod step;
mod taylor;
mod taylor2;

pub use arm::{Evaluation, MapCell, PlanarArm, ToDhArm};
#[cfg(feature = "parallel")]
pub use batch::evaluate_batch;
#[cfg(feature = "std")]
pub use compare::{Discrepancy, compare_with_reference, quantity_values};
pub use dh::DhArm;
pub use enclose::{Enclose, Enclosure};
pub use interval::Interval;
pub use jet::Jet;
/// The linear-algebra crate of every signature here, re-exported so versions agree.
pub use nalgebra;
pub use nalgebra::{SMatrix, SVector};
pub use null_basis::NullBasis;
/// The shared vocabulary: joints, tasks, the validation rules and the quantity table.
pub use nullspace_core::{
    BinOp, DhError, Dim, Dims, Function, Joint, JointKind, MAX_JOINTS, Measure, Op, Quantity,
    Shape, Task, UnknownJointKind, UnknownTask, Value, check, check_limits, validate,
};
/// A criterion expression (needs an allocator, so `std`).
#[cfg(feature = "std")]
pub use nullspace_core::{Criterion, WithNames};
/// The dual numbers [`Real`] is implemented for, re-exported so versions agree.
#[cfg(feature = "std")]
pub use num_dual;
pub use optimality::{
    Extremum, Optimality, Orthonormal, bordered_hessian, classify, extended_jacobian, multiplier,
    principal_curvatures,
};
pub use real::Real;
pub use safe::{CheckedQuantity, EvalError, SafeArm, Tolerances};
#[cfg(feature = "std")]
pub use step::wrap;
pub use step::{extended_jacobian_velocity, extended_system, task_error};
pub use taylor::Taylor;
pub use taylor2::Taylor2;

/// Re-exports for generated code; not a stable API.
#[doc(hidden)]
pub mod __private {
    pub use nalgebra;

    /// A derived arm's criterion (postfix steps, parameters as values) on its `DhArm`;
    /// without `std` there is no reference, and the arm is returned as it is.
    pub fn with_criterion<const N: usize, const M: usize, const R: usize>(
        arm: crate::DhArm<N, M, R>,
        steps: &[crate::Op],
        params: &[f64],
    ) -> Result<crate::DhArm<N, M, R>, crate::DhError> {
        #[cfg(feature = "std")]
        {
            let c = crate::Criterion::from_postfix(steps)
                .expect("the derive writes well-formed steps")
                .bind(params);
            arm.with_criterion(c)
        }
        #[cfg(not(feature = "std"))]
        {
            let _ = (steps, params);
            Ok(arm)
        }
    }
}
