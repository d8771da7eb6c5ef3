//! What a request needs of the machine, checked before the work allocates it: a batch
//! of evaluations, a map. A request beyond the memory available is refused up front with
//! its estimate, not left to the allocator (which aborts the process, Python with it).

use crate::error::Error;

/// The memory available to a new allocation now, in bytes: Linux's `MemAvailable`
/// (`/proc/meminfo`); `None` where it cannot be read (nothing is refused there).
///
/// # Example
/// ```
/// if let Some(bytes) = nullspace_commands::resources::available() {
///     assert!(bytes > 1 << 20);
/// }
/// ```
pub fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// Requests of at most this many bytes (64 MiB) are never refused.
pub const NEVER_REFUSED: u64 = 64 << 20;

/// `Ok` when `need` bytes fit in what is [`available`] (or are at most
/// [`NEVER_REFUSED`]); [`Error::TooLarge`] naming
/// `field`, the estimate, what is available and `advice(available)` otherwise.
///
/// # Errors
/// [`Error::TooLarge`].
///
/// # Example
/// ```
/// use nullspace_commands::resources::check;
/// assert!(check("q", 1 << 10, |_| "fewer rows".into()).is_ok());
/// // (where the memory available cannot be read, nothing is refused)
/// if nullspace_commands::resources::available().is_some() {
///     let e = check("q", 1 << 62, |_| "give fewer rows at a time".into()).unwrap_err();
///     assert!(e.to_string().starts_with("q: needs about 4611686018.4 GB"), "{e}");
/// }
/// ```
pub fn check(
    field: &'static str,
    need: u64,
    advice: impl FnOnce(u64) -> String,
) -> Result<(), Error> {
    // (reading /proc/meminfo costs more than such a request: every small `eval` makes one)
    if need <= NEVER_REFUSED {
        return Ok(());
    }
    match available() {
        Some(available) if need > available => Err(Error::TooLarge {
            field,
            need,
            available,
            advice: advice(available),
        }),
        _ => Ok(()),
    }
}

/// `bytes` for a reader: GB with one decimal above 1 GB, MB below.
pub(crate) fn size(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.1} MB", b / 1e6)
    }
}
