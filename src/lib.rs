//! **nullspace**: closed-form solvers and redundancy-resolution analysis for
//! kinematically redundant planar arms.
//!
//! This facade re-exports the runtime ([`PlanarArm`], [`DhArm`], the optimality
//! quantities) and the derive macro.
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
