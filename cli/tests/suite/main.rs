//! The crate's integration tests, one binary: each module was its own test crate, and
//! linking one binary instead of many is most of what `cargo test` costs on a fresh clone.

mod args;
mod codegen;
mod commands;
mod criteria;
mod interpreted;
mod report;
