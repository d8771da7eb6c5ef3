//! Planar arms known only at run time: a TOML file ([`description`]), a Python call.
//! [`Interpreted`]
//! evaluates the expressions `#[derive(PlanarArm)]` would emit for a spec (the code
//! generator's symbolic model, interpreted instead of compiled), so its values are the
//! derive's; [`with_arm`] hands it to work that is generic over the static dimensions
//! (n, m, r) the analysis needs, one instantiation per shape in [`SUPPORTED`].
//!
//! # Example
//! ```
//! use nullspace_codegen::spec::ArmSpec;
//! use nullspace_interp::{ArmWork, Interpreted, with_arm};
//! use nullspace_runtime::{Joint, PlanarArm, SVector, Task};
//! // the manipulability of a 5-joint arm at θ = 0.3 everywhere, whatever n is
//! struct AtThree;
//! impl ArmWork for AtThree {
//!     type Output = f64;
//!     fn on<const N: usize, const M: usize, const R: usize>(self, arm: &Interpreted<N, M, R>) -> f64 {
//!         arm.manipulability(&SVector::repeat(0.3))
//!     }
//! }
//! let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 5]);
//! assert!(with_arm(&spec, vec![], AtThree).unwrap() > 0.0);
//! ```

mod arm;
pub mod description;
mod dispatch;
mod enclose;
#[cfg(test)]
mod fuzz;
pub mod parts;
mod tape;
pub mod urdf;

pub use arm::Interpreted;
pub use dispatch::{ArmWork, DispatchError, MAX_INTERPRETED_JOINTS, SUPPORTED, supports, with_arm};
