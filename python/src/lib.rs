//! The native half of the `nullspace` Python package: the CLI library's description,
//! evaluation, study and code generator behind pyo3, with numpy arrays in and out. No
//! logic of its own: what a Python call computes is what the same `nullspace` command
//! computes.
//!
//! | file | job |
//! |---|---|
//! | `arm.rs` | `Arm`: a parsed description, its values, its code |
//! | `study.rs` | `Study`: one analysis, its JSON, tables and files |
//! | `error.rs` | the CLI's errors as the package's exceptions |
//! | `interrupt.rs` | long calls that stop on Ctrl-C |
#![forbid(unsafe_code)]

mod arm;
mod error;
mod interrupt;
mod study;

use pyo3::prelude::*;

/// The extension module `nullspace._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<arm::Arm>()?;
    m.add_class::<study::Study>()?;
    // Python's arms are all interpreted: its MAX_JOINTS is the interpreter's limit.
    m.add("MAX_JOINTS", nullspace_interp::MAX_INTERPRETED_JOINTS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
