//! The commands library's integration tests, one binary: the TOML reader and the
//! interpreter against the derive and the reference, criteria from TOML, and `codegen`'s
//! committed output.

mod certified_starts;
mod codegen;
mod criteria;
mod errors;
mod interpreted;
mod optimize;
