//! The crate's integration tests, one binary: each module was its own test crate, and
//! linking one binary instead of many is most of what `cargo test` costs on a fresh clone.

mod common;
mod curvature;
mod null_basis;
mod reference_fd;
mod safe;
