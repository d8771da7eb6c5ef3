//! The CLI's errors as the exceptions of `nullspace.errors` (defined in Python, so that
//! they carry attributes and docstrings users can read).

use nullspace_cli::error::CliError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// `error` as the package's exception: a [`CliError::Description`] as a
/// `DescriptionError` with its file, line and column, and so on.
pub fn to_py(py: Python<'_>, error: CliError) -> PyErr {
    let message = error.to_string();
    let raised = |class: &str, args: (String, Option<(String, usize, usize)>)| -> PyErr {
        let class = py.import("nullspace.errors").and_then(|m| m.getattr(class));
        match class {
            Ok(class) => match args.1 {
                Some((file, line, column)) => match class.call1((args.0, file, line, column)) {
                    Ok(e) => PyErr::from_value(e),
                    Err(e) => e,
                },
                None => match class.call1((args.0,)) {
                    Ok(e) => PyErr::from_value(e),
                    Err(e) => e,
                },
            },
            Err(e) => e,
        }
    };
    match error {
        CliError::Description(d) => raised(
            "DescriptionError",
            (message, Some((d.file, d.line, d.column))),
        ),
        CliError::Unsupported { .. } => raised("UnsupportedArmError", (message, None)),
        CliError::Usage(_) => raised("ArgumentError", (message, None)),
        CliError::Read { .. } | CliError::Write { .. } | CliError::Plot(_) => {
            raised("OutputError", (message, None))
        }
        CliError::Analysis(_) => raised("AnalysisError", (message, None)),
        CliError::Codegen(_) | CliError::Internal { .. } => {
            PyRuntimeError::new_err(format!("nullspace: {message} (a bug: please report it)"))
        }
    }
}
