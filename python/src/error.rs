//! The commands' errors as the exceptions of `nullspace.errors` (defined in Python, so that
//! they carry attributes and docstrings users can read).

use nullspace_commands::Error;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// `error` as the package's exception: a [`Error::Description`] as a
/// `DescriptionError` with its file, line and column, and so on.
pub fn to_py(py: Python<'_>, error: Error) -> PyErr {
    let message = error.to_string();
    let (class, at) = match error {
        Error::Description(d) => ("DescriptionError", Some((d.file, d.line, d.column))),
        Error::Unsupported { .. } => ("UnsupportedArmError", None),
        Error::Invalid { .. } => ("ArgumentError", None),
        Error::Read { .. } | Error::Write { .. } | Error::Plot(_) => ("OutputError", None),
        Error::Analysis(_) => ("AnalysisError", None),
        Error::Codegen(_) | Error::Internal { .. } => {
            return PyRuntimeError::new_err(format!(
                "nullspace: {message} (a bug: please report it)"
            ));
        }
    };
    let raised = py
        .import("nullspace.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|class| match at {
            Some((file, line, column)) => class.call1((message, file, line, column)),
            None => class.call1((message,)),
        });
    match raised {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}
