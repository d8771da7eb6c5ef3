//! The vocabulary every part of **nullspace** shares: the derive (through `nullspace-codegen`),
//! the runtime and the command line. It depends on neither syn nor nalgebra and builds
//! without `std` or an allocator, so the proc-macro side and `no_std` solvers can both use it.
//!
//! | item | what |
//! |---|---|
//! | [`JointKind`], [`Task`], [`Joint`], [`Value`] | how an arm is described |
//! | [`check`], [`validate`], [`DhError`] | the one set of rules a description must satisfy |
//! | [`Dims`], [`MAX_JOINTS`] | the dimensions a redundant planar arm can have |
//! | [`Quantity`] | the table of what generated code computes, which every consumer iterates |
//! | [`Criterion`], [`Measure`] | the criterion H(θ) to maximise (with the `alloc` feature) |
//!
//! # Example
//! ```
//! use nullspace_core::{DhError, Joint, Task, validate};
//! let arm = [Joint::revolute(3.0), Joint::revolute(2.5), Joint::revolute(2.0)];
//! assert_eq!(validate(Task::Position, &arm), Ok(()));
//! assert_eq!(
//!     validate(Task::Pose, &arm),
//!     Err(DhError::NotRedundant { task: Task::Pose, joints: 3 })
//! );
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

#[cfg(feature = "alloc")]
mod criterion;
mod dims;
mod joint;
mod measure;
mod quantity;
mod validate;

#[cfg(feature = "alloc")]
pub use criterion::{Criterion, WithNames};
pub use dims::{Dims, MAX_JOINTS};
pub use joint::{Joint, JointKind, Task, UnknownJointKind, UnknownTask, Value};
pub use measure::{BinOp, Function, Measure, Op};
pub use quantity::{Dim, Quantity, Shape};
pub use validate::{DhError, Literal, check, check_limits, validate};
