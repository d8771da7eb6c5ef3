//! `nullspace analyze`: the paper's Section IV on a described arm, printed, with
//! `study.json` and the figures in the output directory. Any arm the derive takes, up
//! to [`MAX_ANALYZED_JOINTS`] joints: the arm's dimensions are type parameters of the
//! analysis, so each supported (n, m) is one instantiation.

use std::path::Path;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use nullspace_runtime::analysis::{Stage, Study, StudyOptions, StudyPath};

use crate::description::Description;
use crate::error::CliError;
use crate::interpreted::Interpreted;
use crate::output;

/// The most joints `analyze` takes (the analysis is instantiated once per (n, m)).
pub const MAX_ANALYZED_JOINTS: usize = 7;

/// The arm of a description as the analysis runs it: every parameter given.
///
/// # Errors
/// [`CliError::Unsupported`] naming a parameter without a value.
///
/// # Example
/// ```
/// let d = nullspace_cli::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// let arm = nullspace_cli::analyze::study_arm::<3, 2, 1>(&d, "arm.toml").unwrap();
/// # let _ = arm;
/// ```
pub fn study_arm<const N: usize, const M: usize, const R: usize>(
    d: &Description,
    file: &str,
) -> Result<Interpreted<N, M, R>, CliError> {
    let values = d.parameter_values().map_err(|name| CliError::Unsupported {
        file: file.to_string(),
        message: format!("parameter `{name}` has no value: add `{name} = ...` under [parameters]"),
    })?;
    Interpreted::new(&d.spec, values).ok_or_else(|| CliError::Internal {
        step: "building the interpreted arm",
        detail: format!(
            "a {}-joint spec does not fit PlanarArm<{N}, {M}, {R}>",
            d.spec.n()
        ),
    })
}

/// Σ|a_i| (prismatic joints at zero extension): the reach of the arm.
///
/// # Example
/// ```
/// let d = nullspace_cli::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// assert_eq!(nullspace_cli::analyze::reach(&d), 3.0);
/// ```
pub fn reach(d: &Description) -> f64 {
    let values = d.parameter_values().unwrap_or_default();
    d.joints_with(&values).iter().map(|j| j.a.abs()).sum()
}

/// A progress display on standard error (hidden when it is not a terminal, or `quiet`).
///
/// # Example
/// ```
/// let bar = nullspace_cli::analyze::progress(true);
/// assert!(bar.is_hidden());
/// ```
pub fn progress(quiet: bool) -> ProgressBar {
    if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new_spinner()
    }
}

/// What a study produced: the tables as printed, and the figures written.
#[derive(Debug)]
pub struct Analysis {
    /// The tables (the study's `Display`).
    pub report: String,
    /// The figures' stems (each written as PNG and SVG).
    pub figures: Vec<String>,
    /// The number of critical points found.
    pub critical_points: usize,
}

/// Runs the study and writes `study.json` and the figures to `out`.
///
/// `target` is (x, y) or, for a pose task, (x, y, φ); φ defaults to 0 and is held along
/// the path.
///
/// # Errors
/// [`CliError`] for an arm or target the analysis cannot take, a failed analysis or an
/// unwritable `out`.
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::{Circle, StudyPath};
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let out = std::env::temp_dir().join(format!("nullspace-doc-analyze-{}", std::process::id()));
/// let circle = StudyPath::Circle(Circle { r: 1.0, c: 3.0 });
/// let done = nullspace_cli::analyze::analyze(&d, "paper.toml", &[2.0, 0.0], circle, 16, &out, true).unwrap();
/// assert_eq!(done.critical_points, 12);
/// assert!(out.join("study.json").exists() && out.join("fig3_sfs.png").exists());
/// # std::fs::remove_dir_all(&out).unwrap();
/// ```
pub fn analyze(
    d: &Description,
    file: &str,
    target: &[f64],
    path: StudyPath,
    grid: usize,
    out: &Path,
    quiet: bool,
) -> Result<Analysis, CliError> {
    let (n, m) = (d.spec.n(), d.spec.m());
    let usage = |message: String| CliError::Usage(message);
    if target.len() > m {
        return Err(usage(format!(
            "--target has {} coordinates but a {} task has {m}: give X,Y{}",
            target.len(),
            d.spec.task,
            if m == 3 { ",PHI" } else { "" }
        )));
    }
    let options = StudyOptions {
        target: [target[0], target[1]],
        phi: target.get(2).copied().unwrap_or(0.0),
        path,
        map_grid: grid,
        ..StudyOptions::paper(reach(d))
    };
    macro_rules! dispatch {
        ($(($n:literal, $m:literal, $r:literal)),*) => {
            match (n, m) {
                $(($n, $m) => run(&study_arm::<$n, $m, $r>(d, file)?, d, &options, out, quiet),)*
                _ => Err(CliError::Unsupported {
                    file: file.to_string(),
                    message: format!(
                        "`analyze` takes arms of up to {MAX_ANALYZED_JOINTS} joints; this one has {n}. `nullspace codegen` takes up to {} joints.",
                        nullspace_runtime::MAX_JOINTS
                    ),
                }),
            }
        };
    }
    dispatch!(
        (3, 2, 1),
        (4, 2, 2),
        (5, 2, 3),
        (6, 2, 4),
        (7, 2, 5),
        (4, 3, 1),
        (5, 3, 2),
        (6, 3, 3),
        (7, 3, 4)
    )
}

/// The study of one arm type, its JSON and its figures.
fn run<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    d: &Description,
    options: &StudyOptions,
    out: &Path,
    quiet: bool,
) -> Result<Analysis, CliError> {
    output::create_dir(out)?;
    let bar = progress(quiet);
    bar.enable_steady_tick(Duration::from_millis(120));
    let study = Study::run_observed(arm, options, &mut |stage| match stage {
        Stage::Manifold => {
            bar.set_message("finding the self-motion manifold and its critical points")
        }
        Stage::Tracking { done, total } => {
            bar.set_style(
                ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len}")
                    .unwrap_or(ProgressStyle::default_bar()),
            );
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message("tracking the path from each critical point");
        }
        Stage::Map { grid } => {
            bar.set_style(ProgressStyle::default_spinner());
            bar.set_message(format!("θ2–θ3 maps on a {grid}×{grid} torus"));
        }
        Stage::Quotient { samples } => {
            bar.set_style(ProgressStyle::default_spinner());
            bar.set_message(format!(
                "the θ1-quotient torus: {samples} samples, algorithmic singular points"
            ));
        }
        _ => {}
    });
    bar.finish_and_clear();
    let study = study?;
    let files = study.write_figures(arm, out)?;
    let values = d.parameter_values().unwrap_or_default();
    let design = (d.spec.task, d.joints_with(&values));
    let json = serde_json::to_string_pretty(&study.summary(Some(design))).map_err(|e| {
        CliError::Internal {
            step: "serialising study.json",
            detail: e.to_string(),
        }
    })?;
    output::write_atomic(&out.join("study.json"), json.as_bytes())?;
    let mut figures: Vec<String> = files
        .iter()
        .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    figures.dedup();
    Ok(Analysis {
        report: study.to_string(),
        figures,
        critical_points: study.points.len(),
    })
}
