//! Progress on standard error: the steps of `analyze` and the designs of `sweep`
//! (hidden when standard error is not a terminal, or with `--quiet`).

use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use nullspace_commands::analyze::Step;

/// A spinner, hidden when `quiet`.
///
/// # Example
/// ```
/// assert!(nullspace_cli::progress::spinner(true).is_hidden());
/// ```
pub fn spinner(quiet: bool) -> ProgressBar {
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new_spinner()
    };
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// Shows `step` of `analyze` on `bar`: its words, and a bar for a step that counts.
pub fn show(bar: &ProgressBar, step: Step) {
    let (what, count) = step.describe();
    match count {
        Some((done, total)) => {
            bar.set_style(
                ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len}")
                    .unwrap_or(ProgressStyle::default_bar()),
            );
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        }
        None => bar.set_style(ProgressStyle::default_spinner()),
    }
    bar.set_message(what);
}

/// A bar over `total` designs, hidden when `quiet`.
pub fn designs(total: usize, quiet: bool) -> ProgressBar {
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} designs, {eta} left")
            .unwrap_or(ProgressStyle::default_bar()),
    );
    bar.set_message("sweeping");
    bar
}
