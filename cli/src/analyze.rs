//! `nullspace analyze`: the paper's Section IV on a described arm, printed, with
//! `study.json` and the figures in the output directory. Any arm the derive takes, up
//! to [`MAX_ANALYZED_JOINTS`] joints: the arm's dimensions are type parameters of the
//! analysis, so each supported (n, m) is one instantiation.

use std::path::{Path, PathBuf};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use nullspace_analysis::{Stage, Study, StudyOptions, StudyPath, StudySummary};
use nullspace_plot::StudyFigures;
use nullspace_runtime::ToDhArm;

use crate::description::Description;
use crate::error::CliError;
use crate::output;
use nullspace_interp::{ArmWork, DispatchError, Interpreted};

/// The most joints `analyze` takes (the analysis is instantiated once per (n, m)).
pub const MAX_ANALYZED_JOINTS: usize = nullspace_interp::MAX_JOINTS;

/// Every parameter's value: what each command that evaluates the arm (`analyze`, `sweep`,
/// `eval`) checks before it uses the description.
///
/// # Errors
/// [`CliError::Unsupported`] (exit 65) naming the first parameter without a value.
///
/// # Example
/// ```
/// let d = nullspace_cli::description::parse("arm.toml",
///     &format!("{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n", "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(2))).unwrap();
/// let e = nullspace_cli::analyze::values(&d, "arm.toml").unwrap_err();
/// assert_eq!(e.exit_code(), 65);
/// assert!(e.to_string().contains("parameter `l3` has no value"));
/// ```
pub fn values(d: &Description, file: &str) -> Result<Vec<f64>, CliError> {
    d.parameter_values().map_err(|name| CliError::Unsupported {
        file: file.to_string(),
        message: format!("parameter `{name}` has no value: add `{name} = ...` under [parameters]"),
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
    /// The animation files written (GIF), none with `--no-animations`.
    pub animations: usize,
}

/// What to analyse: the target, the path, the map's grid and, for n > 3, its slice.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyPath};
/// let r = nullspace_cli::analyze::Request {
///     target: vec![2.0, 0.0],
///     path: StudyPath::Circle(Circle { r: 1.0, c: 3.0 }),
///     grid: 64,
///     slice: None,
///     command: "nullspace analyze arm.toml --out out".into(),
///     animations: Some(48),
///     starts: None,
///     basis: nullspace_runtime::NullBasis::Pivoted,
///     certify: None,
/// };
/// assert_eq!(r.path.point(0.0), [2.0, 0.0]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// (x, y) or, for a pose task, (x, y, φ); φ defaults to 0 and is held along the path.
    pub target: Vec<f64>,
    /// The path tracked from each start.
    pub path: StudyPath,
    /// Side of the map grid.
    pub grid: usize,
    /// The two joints of the map's slice for n > 3, 0-based (`None`: the first two
    /// revolute joints after the base).
    pub slice: Option<[usize; 2]>,
    /// The command line, as the report quotes it.
    pub command: String,
    /// The runs' animations (GIF) too, with this many frames each; `None`: none.
    pub animations: Option<usize>,
    /// Which critical points to track from; `None`: all for r ≤ 2, the maxima for r ≥ 3.
    pub starts: Option<nullspace_analysis::Starts>,
    /// The null basis of the extended Jacobian method.
    pub basis: nullspace_runtime::NullBasis,
    /// Prove the critical points too, with these options ([`Study::certify`]).
    pub certify: Option<nullspace_analysis::CertifyOptions>,
}

/// Runs the study and writes `study.json` and the figures to `out`.
///
/// # Errors
/// [`CliError`] for an arm or target the analysis cannot take, a failed analysis or an
/// unwritable `out`.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyPath};
/// use nullspace_cli::analyze::{Request, analyze};
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let out = std::env::temp_dir().join(format!("nullspace-doc-analyze-{}", std::process::id()));
/// let path = StudyPath::Circle(Circle { r: 1.0, c: 3.0 });
/// let request = Request {
///     target: vec![2.0, 0.0], path, grid: 16, slice: None, command: "doc".into(), animations: None,
///     starts: None, basis: nullspace_runtime::NullBasis::Pivoted,
///     certify: Some(nullspace_analysis::CertifyOptions::default()),
/// };
/// let done = analyze(&d, "paper.toml", &request, &out, true).unwrap();
/// assert_eq!(done.critical_points, 12);
/// assert!(done.report.contains("its list is proven complete"));
/// assert!(out.join("study.json").exists() && out.join("fig3_sfs.png").exists());
/// # std::fs::remove_dir_all(&out).unwrap();
/// ```
pub fn analyze(
    d: &Description,
    file: &str,
    request: &Request,
    out: &Path,
    quiet: bool,
) -> Result<Analysis, CliError> {
    let options = study_options(d, file, request)?;
    with_arm(
        d,
        file,
        Run {
            options: &options,
            certify: request.certify,
            command: &request.command,
            animations: request.animations,
            out,
            quiet,
        },
    )
}

/// The study's options for `request` on the described arm: the paper's, with the
/// request's target, path, map and starts.
///
/// # Errors
/// [`CliError::Usage`] for a target with more coordinates than the task or a slice the
/// map cannot take; [`CliError::Unsupported`] for a parameter without a value.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyPath};
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let mut request = nullspace_cli::analyze::Request {
///     target: vec![2.0, 0.0], path: StudyPath::Circle(Circle { r: 1.0, c: 3.0 }), grid: 64,
///     slice: None, command: "doc".into(), animations: None, starts: None,
///     basis: nullspace_runtime::NullBasis::Pivoted, certify: None,
/// };
/// assert_eq!(nullspace_cli::analyze::study_options(&d, "paper.toml", &request).unwrap().map_grid, 64);
/// request.target = vec![2.0, 0.0, 0.5]; // a position task has two coordinates
/// assert!(nullspace_cli::analyze::study_options(&d, "paper.toml", &request).is_err());
/// ```
pub fn study_options(
    d: &Description,
    file: &str,
    request: &Request,
) -> Result<StudyOptions, CliError> {
    values(d, file)?;
    let (n, m) = (d.spec.n(), d.spec.m());
    let usage = |message: String| CliError::Usage(message);
    let target = &request.target;
    if target.len() > m {
        return Err(usage(format!(
            "--target has {} coordinates but a {} task has {m}: give X,Y{}",
            target.len(),
            d.spec.task,
            if m == 3 { ",PHI" } else { "" }
        )));
    }
    if let Some(s) = request.slice
        && n == 3
    {
        return Err(usage(format!(
            "--slice {},{}: a 3-joint arm's map is the whole θ2–θ3 torus already",
            s[0] + 1,
            s[1] + 1
        )));
    }
    if let Some(s) = request.slice {
        let revolute = |k: usize| {
            d.spec
                .joints
                .get(k)
                .is_some_and(|j| j.kind == nullspace_codegen::spec::JointKind::Revolute)
        };
        if !(revolute(s[0]) && revolute(s[1])) {
            return Err(usage(format!(
                "--slice {},{}: the map's slice needs two distinct revolute joints among 2..={n}",
                s[0] + 1,
                s[1] + 1
            )));
        }
    }
    let options = StudyOptions {
        target: [target[0], target[1]],
        phi: target.get(2).copied().unwrap_or(0.0),
        path: request.path,
        map_grid: request.grid,
        slice: request.slice,
        starts: request.starts.unwrap_or(if n - m >= 3 {
            nullspace_analysis::Starts::Maxima
        } else {
            nullspace_analysis::Starts::All
        }),
        ..StudyOptions::paper(reach(d))
    };
    Ok(StudyOptions {
        track: nullspace_analysis::TrackOptions {
            basis: request.basis,
            ..options.track
        },
        ..options
    })
}

/// Runs `work` on the described arm, its dimensions as type parameters
/// ([`nullspace_interp::with_arm`]), once every parameter has its value.
///
/// # Errors
/// [`CliError::Unsupported`] for more than [`MAX_ANALYZED_JOINTS`] joints or a parameter
/// without a value; whatever `work` returns.
///
/// # Example
/// ```
/// use nullspace_cli::analyze::with_arm;
/// use nullspace_cli::error::CliError;
/// use nullspace_interp::{ArmWork, Interpreted};
/// struct Joints;
/// impl ArmWork for Joints {
///     type Output = Result<usize, CliError>;
///     fn on<const N: usize, const M: usize, const R: usize>(self, _: &Interpreted<N, M, R>) -> Self::Output {
///         Ok(N)
///     }
/// }
/// let d = nullspace_cli::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(5)).unwrap();
/// assert_eq!(with_arm(&d, "arm.toml", Joints).unwrap(), 5);
/// let long = nullspace_cli::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(8)).unwrap();
/// assert_eq!(with_arm(&long, "arm.toml", Joints).unwrap_err().exit_code(), 65);
/// ```
pub fn with_arm<T, W>(d: &Description, file: &str, work: W) -> Result<T, CliError>
where
    W: ArmWork<Output = Result<T, CliError>>,
{
    let values = values(d, file)?;
    nullspace_interp::with_arm(&d.spec, values, work).map_err(|e| unsupported(file, e))?
}

/// Refuses an arm no instantiation takes, as every command that evaluates one does.
///
/// # Errors
/// [`CliError::Unsupported`] unless [`nullspace_interp::supports`] the arm's (n, m).
pub fn check_supported(d: &Description, file: &str) -> Result<(), CliError> {
    let (n, m) = (d.spec.n(), d.spec.m());
    if nullspace_interp::supports(n, m) {
        Ok(())
    } else {
        Err(unsupported(file, DispatchError::Unsupported { n, m }))
    }
}

fn unsupported(file: &str, e: DispatchError) -> CliError {
    CliError::Unsupported {
        file: file.to_string(),
        message: match e {
            DispatchError::Unsupported { n, .. } => format!(
                "`analyze` and `sweep` take arms of up to {MAX_ANALYZED_JOINTS} joints; this one has {n}. `nullspace codegen` takes up to {} joints.",
                nullspace_runtime::MAX_JOINTS
            ),
            DispatchError::Parameters { .. } => e.to_string(),
        },
    }
}

/// `analyze`'s work: the study, its JSON and its figures.
struct Run<'a> {
    options: &'a StudyOptions,
    certify: Option<nullspace_analysis::CertifyOptions>,
    command: &'a str,
    animations: Option<usize>,
    out: &'a Path,
    quiet: bool,
}

impl ArmWork for Run<'_> {
    type Output = Result<Analysis, CliError>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        run(arm, &self, self.out, self.quiet)
    }
}

/// The study of one arm type, its JSON and its figures.
fn run<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    work: &Run<'_>,
    out: &Path,
    quiet: bool,
) -> Result<Analysis, CliError> {
    // an unwritable `out` fails before the study, not after it
    output::create_dir(out)?;
    let study = observe(arm, work.options, work.certify.as_ref(), quiet)?;
    write(
        arm,
        &study,
        out,
        &Outputs {
            figures: true,
            report: true,
            animations: work.animations,
            command: work.command,
        },
    )
}

/// The study, and its certificate if `certify` asks for one ([`Study::certify`]), the
/// stages shown on a progress display unless `quiet`.
///
/// # Errors
/// [`CliError::Analysis`] when the analysis stops without a result, or the certificate
/// does not cover the arm.
pub fn observe<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    options: &StudyOptions,
    certify: Option<&nullspace_analysis::CertifyOptions>,
    quiet: bool,
) -> Result<Study<N>, CliError> {
    // refused before the study, not after it
    if let Some(c) = certify {
        nullspace_analysis::certifiable(arm, c)?;
    }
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
    let mut study = study?;
    if let Some(c) = certify {
        let bar = progress(quiet);
        bar.enable_steady_tick(Duration::from_millis(120));
        bar.set_message(
            "proving the critical and algorithmic singular points (interval branch-and-prune)",
        );
        let proof = study.certify(arm, c).map(|_| ());
        bar.finish_and_clear();
        proof?;
    }
    Ok(study)
}

/// What [`write()`] writes beside `study.json`.
#[derive(Clone, Copy, Debug)]
pub struct Outputs<'a> {
    /// The figures (PNG and SVG).
    pub figures: bool,
    /// `report.html` (it shows the figures, so it needs `figures`).
    pub report: bool,
    /// The runs' animations with this many frames each; `None`: none.
    pub animations: Option<usize>,
    /// The command line, as the report quotes it.
    pub command: &'a str,
}

/// The study's summary with the arm's design, as `study.json` holds it.
///
/// # Errors
/// [`CliError::Internal`] if the arm has no description (it always has).
pub fn summary<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    study: &Study<N>,
) -> Result<StudySummary, CliError> {
    let design = arm
        .to_dh_arm()
        .map(|a| nullspace_analysis::DesignSummary::of(&a))
        .map_err(|e| CliError::Internal {
            step: "describing the design for study.json",
            detail: e.to_string(),
        })?;
    Ok(study.summary(Some(design)))
}

/// The tables as `analyze` prints them: the criterion, then the study.
pub fn tables<const N: usize>(summary: &StudySummary, study: &Study<N>) -> String {
    // what H is, so that a table of "H" is read as the criterion it is
    match &summary.meta.design {
        Some(design) => format!("Criterion: H = {}\n\n{study}", design.criterion),
        None => study.to_string(),
    }
}

/// Writes `study.json` and what `outputs` asks for to `out`, as `analyze` does.
///
/// # Errors
/// [`CliError::Write`] or [`CliError::Plot`] for an unwritable `out`;
/// [`CliError::Usage`] for a report without its figures.
pub fn write<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    study: &Study<N>,
    out: &Path,
    outputs: &Outputs<'_>,
) -> Result<Analysis, CliError> {
    if outputs.report && !outputs.figures {
        return Err(CliError::Usage(
            "the report shows the figures: write them too".into(),
        ));
    }
    output::create_dir(out)?;
    let summary = summary(arm, study)?;
    let json = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Internal {
        step: "serialising study.json",
        detail: e.to_string(),
    })?;
    output::write_atomic(&out.join("study.json"), json.as_bytes())?;
    let files = if outputs.figures {
        study.write_figures(arm, out)?
    } else {
        Vec::new()
    };
    let mut figures: Vec<String> = files
        .iter()
        .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    figures.dedup();
    let written = if let Some(frames) = outputs.animations {
        study.write_animations(arm, out, frames)?
    } else {
        Vec::new()
    };
    let gifs: Vec<&Path> = written
        .iter()
        .map(PathBuf::as_path)
        .filter(|f| f.extension().is_some_and(|e| e == "gif"))
        .collect();
    // the grids go in the report; the single runs stay beside it in motion/
    let animations: Vec<String> = gifs
        .iter()
        .filter(|f| f.parent() == Some(out))
        .filter_map(|f| f.file_name().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    let tables = tables(&summary, study);
    if outputs.report {
        let page = nullspace_plot::report::html(
            &summary,
            &tables,
            out,
            &figures,
            &animations,
            outputs.command,
        )?;
        output::write_atomic(&out.join("report.html"), page.as_bytes())?;
    }
    Ok(Analysis {
        report: tables,
        figures,
        critical_points: study.points.len(),
        animations: gifs.len(),
    })
}
