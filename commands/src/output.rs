//! Outputs are written whole or not at all ([`nullspace_runtime::io`]), errors naming
//! the file.

use std::path::Path;

use crate::error::Error;

/// Writes `bytes` to `path` atomically.
///
/// # Errors
/// [`Error::Write`]; the temporary file is removed and `path` is untouched.
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// nullspace_commands::output::write_atomic(&dir.join("a.txt"), b"hello").unwrap();
/// assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"hello");
/// assert!(nullspace_commands::output::write_atomic(&dir.join("no/such/dir/a.txt"), b"x").is_err());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    nullspace_runtime::io::write_atomic(path, bytes).map_err(|source| Error::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Creates `dir` and its parents.
///
/// # Errors
/// [`Error::Write`] naming `dir`.
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-dir-{}", std::process::id()));
/// nullspace_commands::output::create_dir(&dir.join("a/b")).unwrap();
/// assert!(dir.join("a/b").is_dir());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })
}
