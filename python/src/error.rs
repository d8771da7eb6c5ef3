//! The commands' errors as the exceptions of `nullspace.errors` (defined in Python, so that
//! they carry attributes and docstrings users can read).

use nullspace_commands::Error;
use nullspace_interp::parts::PartsError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// `error` as the package's exception: a [`Error::Description`] as a
/// `DescriptionError` with its message, file, line and column, and so on.
pub fn to_py(py: Python<'_>, error: Error) -> PyErr {
    let message = error.to_string();
    let class = match error {
        Error::Description(d) => return description(py, d.message, d.file, d.line, d.column, None),
        Error::Unsupported { .. } => "UnsupportedArmError",
        Error::Invalid { .. } => "ArgumentError",
        Error::TooLarge { .. } => "ResourceError",
        Error::Read { .. } | Error::Write { .. } | Error::Plot(_) => "OutputError",
        Error::Analysis(_) => "AnalysisError",
        Error::Codegen(_) | Error::Internal { .. } => {
            return PyRuntimeError::new_err(format!(
                "nullspace: {message} (a bug: please report it)"
            ));
        }
    };
    raise(py, class, (message,))
}

/// A keyword arm's error as a `DescriptionError` whose `field` is the keyword's path.
pub fn of_parts(py: Python<'_>, e: PartsError) -> PyErr {
    description(
        py,
        e.message,
        "<arm>".into(),
        0,
        0,
        Some(e.field.to_string()),
    )
}

/// `nullspace.errors.DescriptionError(message, file, line, column, field)`: the parts
/// passed as they are, so Python reads no message apart.
fn description(
    py: Python<'_>,
    message: String,
    file: String,
    line: usize,
    column: usize,
    field: Option<String>,
) -> PyErr {
    raise(py, "DescriptionError", (message, file, line, column, field))
}

/// `nullspace.errors.<class>(*args)` as the error to raise (or the error that building it
/// raised).
fn raise<'py>(py: Python<'py>, class: &str, args: impl pyo3::call::PyCallArgs<'py>) -> PyErr {
    let raised = py
        .import("nullspace.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|class| class.call1(args));
    match raised {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}
