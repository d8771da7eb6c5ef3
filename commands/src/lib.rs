//! The nullspace commands as a library: an arm described in TOML (read by
//! `nullspace_interp::description`) in, and for each command a typed request with one set of defaults, validated
//! once, whose errors name the request's field. The `nullspace` command line and the
//! Python package are two front ends that convert into these requests.
//!
//! | file | job |
//! |---|---|
//! | `codegen.rs` | spec → the derive's Rust |
//! | `eval.rs` | the checks of configurations, one configuration as text or JSON |
//! | `eval/quantities.rs` | the quantities of one configuration |
//! | `eval/table.rs` | many configurations as one table, in parallel |
//! | `analyze.rs` | the study, its JSON and figures (the arm from `nullspace-interp`) |
//! | `sweep.rs` | designs over link lengths → CSV |
//! | `output.rs` | atomic writes |
//! | `error.rs` | what can go wrong |
//!
//! # Example
//! ```
//! let d = nullspace_interp::description::parse("arm.toml",
//!     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
//! assert!(nullspace_commands::codegen::generate(&d, "arm.toml").unwrap().contains("PlanarArm"));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analyze;
pub mod codegen;
pub mod error;
pub mod eval;
pub mod output;
pub mod sweep;

use std::path::Path;

use nullspace_interp::description;

pub use error::Error;

/// Reads and validates a description file.
///
/// # Errors
/// [`Error::Read`] or [`Error::Description`].
///
/// # Example
/// ```
/// let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"));
/// assert_eq!(nullspace_commands::load(path).unwrap().name, "PaperArm");
/// assert!(nullspace_commands::load(std::path::Path::new("no/such.toml")).is_err());
/// ```
pub fn load(path: &Path) -> Result<description::Description, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(description::parse(&path.display().to_string(), &text)?)
}
