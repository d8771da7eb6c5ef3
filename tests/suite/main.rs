//! The crate's integration tests, one binary: each module was its own test crate, and
//! linking one binary instead of many is most of what `cargo test` costs on a fresh clone.

mod agreement;
mod arms;
mod completeness;
mod criteria;
mod jacobian_dot;
mod lanes;
mod map_cell;
mod msrv;
mod paper;
mod safe_properties;
mod scalars;
