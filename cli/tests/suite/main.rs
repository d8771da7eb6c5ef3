//! The command line's integration tests, one binary: the `nullspace` executable end to
//! end (its arguments, outputs, messages and exit codes) and the report in a browser.

mod args;
mod commands;
mod limits;
mod report;
