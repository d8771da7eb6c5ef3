//! Outputs written whole or not at all: to a temporary file beside the target, then
//! renamed over it, so that a reader never sees half a file. Figures, `study.json`
//! and the CLI's outputs all go through here.

use std::path::{Path, PathBuf};

/// The temporary file beside `path` that [`write_atomic_with`] writes first; it keeps
/// the extension, which some writers (plotters' bitmap backend) read the format from.
fn temporary(path: &Path) -> PathBuf {
    let lossy = |s: &std::ffi::OsStr| s.to_string_lossy().into_owned();
    let stem = path.file_stem().map_or_else(|| "output".into(), lossy);
    let ext = path
        .extension()
        .map(lossy)
        .map_or(String::new(), |e| format!(".{e}"));
    path.with_file_name(format!(".{stem}.tmp-{}{ext}", std::process::id()))
}

/// Lets `write` fill a temporary file beside `path`, then renames it over `path`.
///
/// # Errors
/// What `write` returns, or the rename's error through `io_error`; either way the
/// temporary file is removed and `path` is untouched.
///
/// # Example
/// ```
/// use nullspace_runtime::io::write_atomic_with;
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-io-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("a.txt");
/// write_atomic_with(&path, |tmp| std::fs::write(tmp, "whole"), |e| e).unwrap();
/// // a writer that fails leaves the old contents
/// let failed = write_atomic_with(&path, |_| Err(std::io::Error::other("disk full")), |e| e);
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "whole");
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1); // no temporary left
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic_with<E>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
    io_error: impl FnOnce(std::io::Error) -> E,
) -> Result<(), E> {
    let tmp = temporary(path);
    let result = write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(io_error));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically.
///
/// # Errors
/// The I/O error; `path` is then untouched.
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-io-bytes-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// nullspace_runtime::io::write_atomic(&dir.join("a.txt"), b"hello").unwrap();
/// assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"hello");
/// assert!(nullspace_runtime::io::write_atomic(&dir.join("no/such/dir/a.txt"), b"x").is_err());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |tmp| std::fs::write(tmp, bytes), |e| e)
}
