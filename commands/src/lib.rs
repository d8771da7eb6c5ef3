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
//! | `resources.rs` | what a request needs of the machine, checked before it allocates |
//! | `error.rs` | what can go wrong |
//!
//! # Example
//! ```
//! let d = nullspace_interp::description::parse("arm.toml",
//!     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
//! let code = nullspace_commands::codegen::generate(&d, &Default::default()).unwrap();
//! assert!(code.contains("PlanarArm"));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analyze;
pub mod codegen;
pub mod error;
pub mod eval;
pub mod optimize;
pub mod output;
pub mod resources;
pub mod sweep;

use std::path::Path;

use nullspace_interp::description;
use nullspace_interp::urdf::{Plane, UrdfOptions};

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
    Ok(load_arm(path, &UrdfOptions::default())?.0)
}

/// The arm at `path`: a TOML description, or for a `.urdf` file the planar chain that
/// `urdf` names, with the plane it moves in.
///
/// # Errors
/// [`Error::Read`], [`Error::Description`] (the URDF's too, at its element), and
/// [`Error::Invalid`] for URDF options given with a TOML file.
///
/// # Example
/// ```
/// use nullspace_interp::urdf::UrdfOptions;
/// let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/urdf/three_r.urdf"));
/// let (d, plane) = nullspace_commands::load_arm(path, &UrdfOptions::default()).unwrap();
/// assert_eq!((d.spec.n(), plane.unwrap().joints.len()), (3, 3));
/// ```
pub fn load_arm(
    path: &Path,
    urdf: &UrdfOptions,
) -> Result<(description::Description, Option<Plane>), Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let file = path.display().to_string();
    let text = nullspace_interp::description::decode(&file, &bytes)?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        let (d, plane) = nullspace_interp::urdf::parse(&file, text, urdf)?;
        return Ok((d, Some(plane)));
    }
    let given = [
        ("base", &urdf.base),
        ("tip", &urdf.tip),
        ("task", &urdf.task),
    ];
    if let Some((field, _)) = given.iter().find(|(_, v)| v.is_some()) {
        return Err(Error::Invalid {
            field,
            message: format!(
                "applies to URDF files; {file} is a TOML description (its task is written in it)"
            ),
        });
    }
    Ok((description::parse(&file, text)?, None))
}
