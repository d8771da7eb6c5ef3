//! `nullspace analyze`: the paper's Section IV on a described arm, printed, with
//! `study.json` and the figures in the output directory.

use std::path::Path;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use nullspace_runtime::analysis::{Circle, Stage, Study, StudyOptions};

use crate::description::Description;
use crate::error::CliError;
use crate::interpreted::Interpreted;
use crate::output;

/// The arm of a description the study can run on: 3 revolute joints, a position
/// task, every parameter given.
///
/// # Errors
/// [`CliError::Unsupported`] saying what the description lacks.
///
/// # Example
/// ```
/// let d = nullspace_cli::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// let arm = nullspace_cli::analyze::study_arm(&d, "arm.toml").unwrap();
/// let pose = nullspace_cli::description::parse("arm.toml",
///     &format!("task = \"pose\"\n{}", "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(4))).unwrap();
/// assert!(nullspace_cli::analyze::study_arm(&pose, "arm.toml").is_err());
/// # let _ = arm;
/// ```
pub fn study_arm(d: &Description, file: &str) -> Result<Interpreted<3, 2, 1>, CliError> {
    use nullspace_codegen::spec::{JointKind, Task};
    let unsupported = |message: String| CliError::Unsupported {
        file: file.to_string(),
        message,
    };
    let revolute = d.spec.joints.iter().all(|j| j.kind == JointKind::Revolute);
    if d.spec.n() != 3 || d.spec.task != Task::Position || !revolute {
        return Err(unsupported(format!(
            "the paper's analysis needs 3 revolute joints and a position task (its θ2–θ3 torus); this arm has {} joint(s){}, {} task. `nullspace codegen` takes any arm.",
            d.spec.n(),
            if revolute {
                ""
            } else {
                " with a prismatic one"
            },
            if d.spec.task == Task::Position {
                "a position"
            } else {
                "a pose"
            },
        )));
    }
    let values = d.parameter_values().map_err(|name| {
        unsupported(format!(
            "parameter `{name}` has no value: add `{name} = ...` under [parameters]"
        ))
    })?;
    Interpreted::new(&d.spec, values).ok_or_else(|| CliError::Internal {
        step: "building the interpreted arm",
        detail: format!(
            "a {}-joint spec does not fit PlanarArm<3, 2, 1>",
            d.spec.n()
        ),
    })
}

/// Σ|a_i|: the reach of a revolute arm.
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

/// Runs the study and writes `study.json` and the figures to `out`.
///
/// # Errors
/// [`CliError`] for an unsupported arm, a failed analysis or an unwritable `out`.
///
/// # Example
/// ```
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let out = std::env::temp_dir().join(format!("nullspace-doc-analyze-{}", std::process::id()));
/// let study = nullspace_cli::analyze::analyze(&d, "paper.toml", (2.0, 0.0), (1.0, 3.0), 16, &out, true).unwrap();
/// assert_eq!(study.points.len(), 12);
/// assert!(out.join("study.json").exists() && out.join("fig3_sfs.png").exists());
/// # std::fs::remove_dir_all(&out).unwrap();
/// ```
pub fn analyze(
    d: &Description,
    file: &str,
    target: (f64, f64),
    circle: (f64, f64),
    grid: usize,
    out: &Path,
    quiet: bool,
) -> Result<Study, CliError> {
    let arm = study_arm(d, file)?;
    output::create_dir(out)?;
    let options = StudyOptions {
        target: [target.0, target.1],
        circle: Circle {
            r: circle.0,
            c: circle.1,
        },
        map_grid: grid,
        ..StudyOptions::paper(reach(d))
    };
    let bar = progress(quiet);
    bar.enable_steady_tick(Duration::from_millis(120));
    let study = Study::run_observed(&arm, &options, &mut |stage| match stage {
        Stage::Manifold => bar.set_message("tracing the self-motion manifold"),
        Stage::Tracking { done, total } => {
            bar.set_style(
                ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len}")
                    .unwrap_or(ProgressStyle::default_bar()),
            );
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message("tracking the circle from each critical point");
        }
        Stage::Map { grid } => {
            bar.set_style(ProgressStyle::default_spinner());
            bar.set_message(format!("θ2–θ3 maps on a {grid}×{grid} torus"));
        }
        _ => {}
    });
    bar.finish_and_clear();
    let study = study?;
    study.write_figures(&arm, out)?;
    let values = d.parameter_values().unwrap_or_default();
    let design = (nullspace_runtime::Task::Position, d.joints_with(&values));
    let json = serde_json::to_string_pretty(&study.summary(Some(design))).map_err(|e| {
        CliError::Internal {
            step: "serialising study.json",
            detail: e.to_string(),
        }
    })?;
    output::write_atomic(&out.join("study.json"), json.as_bytes())?;
    Ok(study)
}
