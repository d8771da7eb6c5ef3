//! **nullspace**: closed-form solvers and redundancy-resolution analysis for
//! kinematically redundant planar arms.
//!
//! This facade re-exports the derive macro, the runtime ([`PlanarArm`], [`DhArm`], the
//! optimality quantities) and by feature the crates of the other jobs:
//!
//! | feature | what it adds | crate |
//! |---|---|---|
//! | `std` (default) | the num-dual reference, [`compare_with_reference`], criteria | `nullspace-runtime` with `std` |
//! | `parallel` | `evaluate_batch` on rayon's threads | `nullspace-runtime` with `parallel` |
//! | `analysis` | [`analysis`]: manifolds, critical points, maps, tracking, the study | `nullspace-analysis` |
//! | `plot` | [`plot`]: figures, animations, the HTML report | `nullspace-plot` |
//! | `interp` | [`interp`]: arms from TOML descriptions, interpreted | `nullspace-interp` |
//! | `serde` | `serde::Serialize` on results | |
//!
//! The default, `std`, is what a crate that derives arms and evaluates them needs: it
//! compiles neither the analysis nor plotters nor rayon. Without default features the
//! solvers build for `no_std` targets. The README's main job (`cargo run --release
//! --example paper`) turns on `plot` through this crate's dev-dependency on itself.
//!
//! # Example
//! ```
//! use nullspace::{DhArm, PlanarArm};
//! let arm = DhArm::paper();
//! let h = arm.manipulability(&[0.0, 1.0, 1.0].into());
//! assert!(h > 0.0);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub use nullspace_derive::PlanarArm;
// One path per item: the runtime's helpers (linear algebra, minors, null-basis formulas,
// file writing) stay in `nullspace_runtime`; `lanes` is here because the guide's four-lane
// evaluation and the derived code use it.
#[doc(hidden)]
pub use nullspace_runtime::__private;
#[cfg(feature = "parallel")]
pub use nullspace_runtime::evaluate_batch;
pub use nullspace_runtime::{
    BinOp, CheckedQuantity, DhArm, DhError, Dim, Dims, Enclose, Enclosure, EvalError, Evaluation,
    Extremum, Function, Interval, Jet, Joint, JointKind, MAX_JOINTS, MapCell, Measure, NullBasis,
    Op, Optimality, Orthonormal, PlanarArm, Quantity, Real, SMatrix, SVector, SafeArm, Shape, Task,
    Taylor, ToDhArm, Tolerances, UnknownJointKind, UnknownTask, Value, bordered_hessian, check,
    check_limits, classify, extended_jacobian, extended_jacobian_velocity, extended_system, lanes,
    multiplier, nalgebra, principal_curvatures, task_error, validate,
};
#[cfg(feature = "std")]
pub use nullspace_runtime::{
    Criterion, Discrepancy, WithNames, compare_with_reference, num_dual, quantity_values,
};

/// The analysis of Sections III–IV (feature `analysis`): the `nullspace-analysis` crate.
#[cfg(feature = "analysis")]
pub use nullspace_analysis as analysis;
/// Arms described at run time (feature `interp`): the `nullspace-interp` crate.
#[cfg(feature = "interp")]
pub use nullspace_interp as interp;
/// Figures, animations and the HTML report (feature `plot`): the `nullspace-plot` crate.
#[cfg(feature = "plot")]
pub use nullspace_plot as plot;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The guide's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/guide.md")]
struct GuideDoctests;

#[cfg(doctest)]
#[doc = include_str!("../docs/criteria.md")]
struct CriteriaDoctests;

/// The derive macro's example (its crate runs no doctests: see macros/derive/src/lib.rs).
#[cfg(doctest)]
#[doc = include_str!("../macros/derive/src/planar_arm.md")]
struct DeriveDoctests;
