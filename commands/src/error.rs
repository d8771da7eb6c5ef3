//! What can go wrong in a command: the input, the request, the work or the output.

use std::path::PathBuf;

use nullspace_interp::description::DescriptionError;

/// A failure of one command.
///
/// # Example
/// ```
/// use nullspace_commands::Error;
/// let e = Error::Invalid { field: "links", message: "link 4: the arm has links 1 to 3".into() };
/// assert_eq!(e.to_string(), "links: link 4: the arm has links 1 to 3");
/// ```
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The description could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The description is not valid.
    #[error(transparent)]
    Description(#[from] DescriptionError),
    /// The description is valid but the command cannot take it.
    #[error("{file}: {message}")]
    Unsupported {
        /// The file.
        file: String,
        /// Why, and what would work.
        message: String,
    },
    /// A field of the request is out of range for this arm: the field as the request
    /// names it (`target`, `slice`, `q`, ...), and why.
    #[error("{field}: {message}")]
    Invalid {
        /// The request's field.
        field: &'static str,
        /// What is wrong with it, and what would work.
        message: String,
    },
    /// A request needs more memory than the machine has available: refused before the
    /// work allocates it ([`crate::resources::check`]).
    #[error("{field}: needs about {} of memory, more than the {} available: {advice}", crate::resources::size(*need), crate::resources::size(*available))]
    TooLarge {
        /// The request's field that sets the size (`q`, `grid`, ...).
        field: &'static str,
        /// The estimate, in bytes.
        need: u64,
        /// What was available, in bytes.
        available: u64,
        /// What would fit.
        advice: String,
    },
    /// An output could not be written (nothing partial is left behind).
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file or directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Figures could not be written.
    #[error("cannot write figures: {0}")]
    Plot(#[from] nullspace_plot::PlotError),
    /// The analysis stopped without a result.
    #[error("analysis failed: {0}")]
    Analysis(#[from] nullspace_analysis::AnalysisError),
    /// The code generator rejected what the description accepted (a bug).
    #[error("code generation failed: {0}")]
    Codegen(#[from] nullspace_codegen::SpecError),
    /// A step that cannot fail on valid input failed (a bug): which step, and why.
    #[error("internal error while {step}: {detail}")]
    Internal {
        /// What was being done, e.g. "serialising study.json".
        step: &'static str,
        /// The underlying message.
        detail: String,
    },
}

impl Error {
    /// A request's `field` refused, and why.
    pub(crate) fn invalid(field: &'static str, message: impl Into<String>) -> Self {
        Error::Invalid {
            field,
            message: message.into(),
        }
    }
}
