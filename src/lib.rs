//! **nullspace**: closed-form solvers and redundancy-resolution analysis for
//! kinematically redundant planar arms.
//!
//! This facade re-exports the runtime ([`PlanarArm`], [`DhArm`], the optimality
//! quantities), the derive macro, and by feature the crates of the other jobs:
//!
//! | feature | module | crate |
//! |---|---|---|
//! | `std` | the reference, `evaluate_batch` | `nullspace-runtime` with `std` |
//! | `analysis` | [`analysis`]: manifolds, critical points, maps, tracking, the study | `nullspace-analysis` |
//! | `plot` | [`plot`]: figures, animations, the HTML report | `nullspace-plot` |
//!
//! The default (`std`, `analysis`, `plot`) runs the README's main job; without default
//! features the solvers build for `no_std` targets.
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
pub use nullspace_runtime::*;

/// The analysis of Sections III–IV (feature `analysis`): the `nullspace-analysis` crate.
#[cfg(feature = "analysis")]
pub use nullspace_analysis as analysis;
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
