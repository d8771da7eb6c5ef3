//! What can go wrong, and the exit code each class of failure gets (sysexits.h).

use std::path::PathBuf;

use crate::description::DescriptionError;

/// A failure of one command.
///
/// # Example
/// ```
/// use nullspace_cli::error::CliError;
/// let e = CliError::Usage("--link 4: the arm has links 1 to 3".into());
/// assert_eq!((e.to_string().as_str(), e.exit_code()), ("--link 4: the arm has links 1 to 3", 64));
/// ```
#[derive(Debug, thiserror::Error)]
pub enum CliError {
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
    /// An argument is out of range for this description.
    #[error("{0}")]
    Usage(String),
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

/// The exit codes, sysexits.h's names.
pub mod exit {
    /// EX_USAGE: an argument is wrong (clap's own usage errors exit with 2).
    pub const USAGE: u8 = 64;
    /// EX_DATAERR: the description is not valid, or the command cannot take it.
    pub const DATA: u8 = 65;
    /// EX_NOINPUT: the description cannot be read.
    pub const NO_INPUT: u8 = 66;
    /// EX_SOFTWARE: an internal error (a bug).
    pub const SOFTWARE: u8 = 70;
    /// EX_CANTCREAT: an output cannot be written.
    pub const CANT_CREATE: u8 = 73;
    /// The analysis ran and stopped without a result.
    pub const ANALYSIS: u8 = 1;
}

impl CliError {
    /// The process exit code: 65 bad input data, 66 unreadable input, 64 usage,
    /// 73 cannot create output, 70 internal error, 1 analysis failure.
    ///
    /// # Example
    /// ```
    /// let e = nullspace_cli::description::parse("a.toml", "[[joint]").unwrap_err();
    /// use nullspace_cli::error::{CliError, exit};
    /// assert_eq!(CliError::from(e).exit_code(), exit::DATA);
    /// ```
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Read { .. } => exit::NO_INPUT,
            CliError::Description(_) | CliError::Unsupported { .. } => exit::DATA,
            CliError::Usage(_) => exit::USAGE,
            CliError::Write { .. } | CliError::Plot(_) => exit::CANT_CREATE,
            CliError::Codegen(_) | CliError::Internal { .. } => exit::SOFTWARE,
            CliError::Analysis(_) => exit::ANALYSIS,
        }
    }
}
