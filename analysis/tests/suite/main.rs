//! The crate's integration tests, one binary (linking one binary instead of many is most
//! of what `cargo test` costs on a fresh clone).

mod any_arm;
mod certify;
mod curves;
mod enclosures;
mod interrupt;
mod limits;
mod loops;
mod stops;
mod time_limit;
