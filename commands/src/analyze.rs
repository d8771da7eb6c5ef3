//! `nullspace analyze`: the paper's Section IV on a described arm, printed, with
//! `study.json` and the figures in the output directory. Any arm the derive takes, up
//! to [`MAX_INTERPRETED_JOINTS`](nullspace_interp::MAX_INTERPRETED_JOINTS) joints: the arm's dimensions are type parameters of the
//! analysis, so each supported (n, m) is one instantiation.

use std::path::{Path, PathBuf};

use nullspace_analysis::{
    CertifyOptions, Circle, Stage, Starts, Study, StudyOptions, StudyPath, StudySummary,
};
use nullspace_codegen::spec::JointKind;
use nullspace_plot::StudyFigures;
use nullspace_runtime::{NullBasis, ToDhArm};

use crate::error::Error;
use crate::output;
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, DispatchError, Interpreted};

/// Every parameter's value: what each command that evaluates the arm (`analyze`, `sweep`,
/// `eval`) checks before it uses the description.
///
/// # Errors
/// [`Error::Unsupported`] (exit 65) naming the first parameter without a value.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml",
///     &format!("{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n", "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(2))).unwrap();
/// let e = nullspace_commands::analyze::values(&d, "arm.toml").unwrap_err();
/// assert!(matches!(e, nullspace_commands::Error::Unsupported { .. }));
/// assert!(e.to_string().contains("parameter `l3` has no value"));
/// ```
pub fn values(d: &Description, file: &str) -> Result<Vec<f64>, Error> {
    d.parameter_values().map_err(|name| Error::Unsupported {
        file: file.to_string(),
        message: format!("parameter `{name}` has no value: add `{name} = ...` under [parameters]"),
    })
}

/// Σ|a_i| (prismatic joints at zero extension): the reach of the arm.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// assert_eq!(nullspace_commands::analyze::reach(&d), 3.0);
/// ```
pub fn reach(d: &Description) -> f64 {
    let values = d.parameter_values().unwrap_or_default();
    d.joints_with(&values).iter().map(|j| j.a.abs()).sum()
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
    /// The animation files written (GIF), none when the request asks for none.
    pub animations: usize,
}

/// Frames an animation may have: 2 (a start and an end) to 960 (20 s at 48 frames a second).
pub const FRAMES: std::ops::RangeInclusive<usize> = 2..=960;

/// Frames per animation unless the request says otherwise (one second at 48 a second).
pub const FRAMES_DEFAULT: usize = 48;

/// The names of [`Starts`] a front end offers (`--starts`, Python's `starts=`), with
/// what each means: one table for the CLI's help and Python's check.
pub const STARTS: &[(&str, Starts, &str)] = &[
    ("all", Starts::All, "every critical point"),
    ("maxima", Starts::Maxima, "the maxima only"),
];

/// The names of the null bases a front end offers (`--basis`, Python's `basis=`).
pub const BASES: &[(&str, NullBasis, &str)] = &[
    (
        "pivoted",
        NullBasis::Pivoted,
        "the largest m×m minor as pivot: a basis wherever J has full rank",
    ),
    (
        "adjugate",
        NullBasis::Adjugate,
        "the paper's fixed pivot J_m (the first m columns)",
    ),
];

/// The value `name` stands for in `table` ([`STARTS`], [`BASES`]).
///
/// # Errors
/// [`Error::Invalid`] naming `field` and the names there are.
///
/// # Example
/// ```
/// use nullspace_commands::analyze::{BASES, STARTS, named};
/// assert_eq!(named("starts", STARTS, "maxima").unwrap(), nullspace_analysis::Starts::Maxima);
/// assert!(named("basis", BASES, "unit").unwrap_err().to_string().starts_with("basis: `unit`"));
/// ```
pub fn named<T: Copy>(
    field: &'static str,
    table: &[(&str, T, &str)],
    name: &str,
) -> Result<T, Error> {
    table
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, v, _)| v)
        .ok_or_else(|| {
            let names: Vec<String> = table.iter().map(|(n, _, _)| format!("\"{n}\"")).collect();
            Error::invalid(field, format!("`{name}`: give {}", names.join(" or ")))
        })
}

/// What to analyse: the target, the path, the map and its slice, the starts, the basis, a
/// certificate, the animations, and where the request came from. [`Request::default`] is
/// the one set of defaults: the command line's and Python's, and what [`Request::options`]
/// gives a Rust caller.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyPath};
/// let r = nullspace_commands::analyze::Request {
///     path: StudyPath::Line { from: [1.0, 0.0], to: [2.0, 0.0] },
///     ..Default::default()
/// };
/// assert_eq!((r.grid, r.animations, r.target), (256, Some(48), None));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// (x, y) or, for a pose task, (x, y, φ) (φ defaults to 0 and is held along the path);
    /// `None`: where the path starts.
    pub target: Option<Vec<f64>>,
    /// The path tracked from each start (default: the circle r = 1, c = 3 of Eq. 18).
    pub path: StudyPath,
    /// Side of the map grid, in [`nullspace_analysis::GRID_SIDES`] (default 256).
    pub grid: usize,
    /// The two joints of the map's slice for n > 3, numbered from 1 as users number them
    /// (`None`: the first two revolute joints after the base).
    pub slice: Option<[usize; 2]>,
    /// Which critical points to track from (default: all for r ≤ 2, the maxima for r ≥ 3).
    pub starts: Starts,
    /// The null basis of the extended Jacobian method (default: pivoted).
    pub basis: NullBasis,
    /// Prove the critical points too, with these options ([`Study::certify`]).
    pub certify: Option<CertifyOptions>,
    /// The runs' animations (GIF), with this many frames each ([`FRAMES`]); `None`: none.
    pub animations: Option<usize>,
    /// Where the request came from, as the report quotes it: the command line, or the
    /// Python call with its keywords.
    pub provenance: String,
    /// Seconds after which the stages still to come are skipped and the one under way stopped: `study.json` is then
    /// a partial record that says what was not done ([`nullspace_analysis::Partial`]).
    pub time_limit: Option<f64>,
}

impl Default for Request {
    fn default() -> Self {
        Self {
            target: None,
            path: StudyPath::Circle(Circle { r: 1.0, c: 3.0 }),
            grid: 256,
            slice: None,
            starts: Starts::ByRedundancy,
            basis: NullBasis::Pivoted,
            certify: None,
            animations: Some(FRAMES_DEFAULT),
            provenance: "nullspace_commands::analyze::Request::default()".into(),
            time_limit: None,
        }
    }
}

impl Request {
    /// The stage-1 target: the request's, or where the path starts.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::StudyPath;
    /// let r = nullspace_commands::analyze::Request {
    ///     path: StudyPath::Line { from: [1.0, 0.5], to: [2.0, 0.0] }, ..Default::default()
    /// };
    /// assert_eq!(r.target(), vec![1.0, 0.5]);
    /// ```
    pub fn target(&self) -> Vec<f64> {
        // (+ 0.0 turns the −0 of −r sin 0 into 0 for the report)
        self.target
            .clone()
            .unwrap_or_else(|| self.path.point(0.0).iter().map(|v| v + 0.0).collect())
    }

    /// The study's options for this request on the described arm, every field checked
    /// once here: the paper's settings with the request's target, path, map and starts.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field (`target`, `circle`, `line`, `grid`, `slice`,
    /// `animations`, `certify`, `time_limit`) that the arm cannot take; [`Error::TooLarge`]
    /// for a map beyond the memory available; [`Error::Unsupported`] for a
    /// parameter without a value.
    ///
    /// # Example
    /// ```
    /// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
    /// let mut request = nullspace_commands::analyze::Request { grid: 64, ..Default::default() };
    /// assert_eq!(request.options(&d, "paper.toml").unwrap().map_grid, 64);
    /// request.target = Some(vec![2.0, 0.0, 0.5]); // a position task has two coordinates
    /// let e = request.options(&d, "paper.toml").unwrap_err();
    /// assert!(e.to_string().starts_with("target: 3 coordinates"));
    /// ```
    pub fn options(&self, d: &Description, file: &str) -> Result<StudyOptions, Error> {
        values(d, file)?;
        let (n, m) = (d.spec.n(), d.spec.m());
        let target = self.target();
        if !(2..=m).contains(&target.len()) {
            return Err(Error::invalid(
                "target",
                format!(
                    "{} coordinate{}, but a {} task has {m}: give (x, y){}",
                    target.len(),
                    if target.len() == 1 { "" } else { "s" },
                    d.spec.task,
                    if m == 3 { " or (x, y, φ)" } else { "" }
                ),
            ));
        }
        if let Some(x) = target.iter().find(|x| !x.is_finite()) {
            return Err(Error::invalid("target", format!("{x} is not finite")));
        }
        check_path(&self.path)?;
        let map_bytes = nullspace_analysis::TorusMap::<3>::bytes(self.grid);
        if !nullspace_analysis::GRID_SIDES.contains(&self.grid) {
            // above the range, what it would take
            let need = if self.grid > *nullspace_analysis::GRID_SIDES.end() {
                format!(
                    " (a {}² map would need about {} of memory)",
                    self.grid,
                    crate::resources::size(map_bytes)
                )
            } else {
                String::new()
            };
            return Err(Error::invalid(
                "grid",
                format!(
                    "{} is not in {:?}{need}",
                    self.grid,
                    nullspace_analysis::GRID_SIDES
                ),
            ));
        }
        crate::resources::check("grid", map_bytes, |available| {
            let side = (1..=self.grid)
                .rev()
                .find(|&g| nullspace_analysis::TorusMap::<3>::bytes(g) <= available)
                .unwrap_or(0);
            format!("a {}² map; give a grid of at most {side}", self.grid)
        })?;
        let slice = match self.slice {
            Some([a, b]) if a == 0 || b == 0 => {
                return Err(Error::invalid(
                    "slice",
                    format!("{a},{b}: joints are numbered from 1 (the base) to {n}"),
                ));
            }
            other => other.map(|[a, b]| [a - 1, b - 1]),
        };
        let kinds: Vec<JointKind> = d.spec.joints.iter().map(|j| j.kind).collect();
        nullspace_analysis::map_slice(&kinds, slice).map_err(|e| Error::invalid("slice", e))?;
        if let Some(frames) = self.animations
            && !FRAMES.contains(&frames)
        {
            return Err(Error::invalid(
                "animations",
                format!("{frames} frames is not in {FRAMES:?}"),
            ));
        }
        if let Some(c) = &self.certify
            && !(c.seconds.is_finite() && c.seconds > 0.0)
        {
            return Err(Error::invalid(
                "certify",
                format!("{} is not a positive number of seconds", c.seconds),
            ));
        }
        if let Some(t) = self.time_limit
            && !(t.is_finite() && t > 0.0)
        {
            return Err(Error::invalid(
                "time_limit",
                format!("{t} is not a positive number of seconds"),
            ));
        }
        let options = StudyOptions {
            time_limit: self.time_limit,
            target: [target[0], target[1]],
            phi: target.get(2).copied().unwrap_or(0.0),
            path: self.path,
            map_grid: self.grid,
            slice,
            starts: self.starts,
            ..StudyOptions::paper(reach(d))
        };
        Ok(StudyOptions {
            track: nullspace_analysis::TrackOptions {
                basis: self.basis,
                ..options.track
            },
            ..options
        })
    }
}

/// A path any study can track: a circle of positive radius, or a line between two distinct
/// points, every number finite (the one check, for `analyze` and `sweep`).
///
/// # Errors
/// [`Error::Invalid`] naming `circle` or `line`.
pub(crate) fn check_path(path: &StudyPath) -> Result<(), Error> {
    match *path {
        StudyPath::Circle(Circle { r, c }) if !(r.is_finite() && c.is_finite() && r > 0.0) => {
            Err(Error::invalid(
                "circle",
                format!("({r}, {c}): the radius must be positive and both finite"),
            ))
        }
        StudyPath::Line { from, to }
            if from.iter().chain(&to).any(|v| !v.is_finite()) || from == to =>
        {
            Err(Error::invalid(
                "line",
                format!("{from:?} to {to:?}: the ends must be finite and distinct"),
            ))
        }
        _ => Ok(()),
    }
}

/// Runs `work` on the described arm, its dimensions as type parameters
/// ([`nullspace_interp::with_arm`]), once every parameter has its value.
///
/// # Errors
/// [`Error::Unsupported`] for more than [`MAX_INTERPRETED_JOINTS`](nullspace_interp::MAX_INTERPRETED_JOINTS) joints or a parameter
/// without a value; whatever `work` returns.
///
/// # Example
/// ```
/// use nullspace_commands::analyze::with_described_arm;
/// use nullspace_commands::error::Error;
/// use nullspace_interp::{ArmWork, Interpreted};
/// struct Joints;
/// impl ArmWork for Joints {
///     type Output = Result<usize, Error>;
///     fn on<const N: usize, const M: usize, const R: usize>(self, _: &Interpreted<N, M, R>) -> Self::Output {
///         Ok(N)
///     }
/// }
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(5)).unwrap();
/// assert_eq!(with_described_arm(&d, "arm.toml", Joints).unwrap(), 5);
/// let long = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(8)).unwrap();
/// assert!(matches!(with_described_arm(&long, "arm.toml", Joints), Err(Error::Unsupported { .. })));
/// ```
pub fn with_described_arm<T, W>(d: &Description, file: &str, work: W) -> Result<T, Error>
where
    W: ArmWork<Output = Result<T, Error>>,
{
    let values = values(d, file)?;
    nullspace_interp::with_arm(&d.spec, values, work).map_err(|e| unsupported(file, e))?
}

/// Refuses an arm no instantiation takes, as every command that evaluates one does.
///
/// # Errors
/// [`Error::Unsupported`] unless [`nullspace_interp::supports`] the arm's (n, m).
pub fn check_supported(d: &Description, file: &str) -> Result<(), Error> {
    let (n, m) = (d.spec.n(), d.spec.m());
    if nullspace_interp::supports(n, m) {
        Ok(())
    } else {
        Err(unsupported(file, DispatchError::Unsupported { n, m }))
    }
}

fn unsupported(file: &str, e: DispatchError) -> Error {
    Error::Unsupported {
        file: file.to_string(),
        message: match e {
            DispatchError::Unsupported { n, .. } => format!(
                "`analyze` and `sweep` take arms of up to {} joints; this one has {n}. `nullspace codegen` takes up to {} joints.",
                nullspace_interp::MAX_INTERPRETED_JOINTS,
                nullspace_runtime::MAX_JOINTS
            ),
            DispatchError::Parameters { .. } => e.to_string(),
        },
    }
}

/// A step of `analyze`, for a progress display: a stage of the study, then the certificate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Step {
    /// A stage of [`Study::run_observed`].
    Study(Stage),
    /// Proving the critical and algorithmic singular points ([`Study::certify`]).
    Certificate,
}

impl Step {
    /// What the step does, in words, and for a step that counts, how many of how many
    /// are done: what every front end's progress display shows.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::Stage;
    /// use nullspace_commands::analyze::Step;
    /// let (what, count) = Step::Study(Stage::Tracking { done: 2, total: 12 }).describe();
    /// assert_eq!((what.as_str(), count), ("tracking the path from each critical point", Some((2, 12))));
    /// ```
    pub fn describe(self) -> (String, Option<(usize, usize)>) {
        match self {
            Self::Study(Stage::Manifold) => (
                "finding the self-motion manifold and its critical points".into(),
                None,
            ),
            Self::Study(Stage::Tracking { done, total }) => (
                "tracking the path from each critical point".into(),
                Some((done, total)),
            ),
            Self::Study(Stage::Map { grid }) => {
                (format!("θ2–θ3 maps on a {grid}×{grid} torus"), None)
            }
            Self::Study(Stage::Quotient { samples }) => (
                format!("the θ1-quotient torus: {samples} samples, algorithmic singular points"),
                None,
            ),
            Self::Certificate => (
                "proving the critical and algorithmic singular points (interval branch-and-prune)"
                    .into(),
                None,
            ),
            // (Stage may grow)
            Self::Study(_) => ("analysing".into(), None),
        }
    }
}

/// Runs the study `request` asks for and writes `study.json`, the figures, the report and
/// the animations to `out`, calling `on` as each step starts.
///
/// # Errors
/// [`Error`] for an arm or request the analysis cannot take, a failed analysis or an
/// unwritable `out`.
///
/// # Example
/// ```
/// use nullspace_commands::analyze::{Request, analyze};
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let out = std::env::temp_dir().join(format!("nullspace-doc-analyze-{}", std::process::id()));
/// let request = Request {
///     target: Some(vec![2.0, 0.0]), grid: 16, animations: None,
///     certify: Some(nullspace_analysis::CertifyOptions::default()),
///     ..Default::default()
/// };
/// let done = analyze(&d, "paper.toml", &request, &out, &mut |_| {}).unwrap();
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
    on: &mut dyn FnMut(Step),
) -> Result<Analysis, Error> {
    let options = request.options(d, file)?;
    with_described_arm(
        d,
        file,
        Run {
            options: &options,
            request,
            out,
            on,
        },
    )
}

/// `analyze`'s work: the study, its JSON and its figures.
struct Run<'a> {
    options: &'a StudyOptions,
    request: &'a Request,
    out: &'a Path,
    on: &'a mut dyn FnMut(Step),
}

impl ArmWork for Run<'_> {
    type Output = Result<Analysis, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        // an unwritable `out` fails before the study, not after it
        output::create_dir(self.out)?;
        let study = observe(arm, self.options, self.request.certify.as_ref(), self.on)?;
        write(
            arm,
            &study,
            self.out,
            &Outputs {
                figures: true,
                report: true,
                animations: self.request.animations,
                provenance: &self.request.provenance,
            },
        )
    }
}

/// The study, and its certificate if `certify` asks for one ([`Study::certify`]),
/// calling `on` as each step starts.
///
/// # Errors
/// [`Error::Analysis`] when the analysis stops without a result, or the certificate
/// does not cover the arm.
pub fn observe<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    options: &StudyOptions,
    certify: Option<&CertifyOptions>,
    on: &mut dyn FnMut(Step),
) -> Result<Study<N>, Error> {
    // refused before the study, not after it
    if let Some(c) = certify {
        nullspace_analysis::certifiable(arm, c)?;
    }
    let started = std::time::Instant::now();
    let mut study = Study::run_observed(arm, options, &mut |stage| on(Step::Study(stage)))?;
    if let Some(c) = certify {
        // within the time limit: the search gets half of what is left (its check after
        // it takes up to as long again), and nothing once the study was cut short
        let left = options
            .time_limit
            .map(|limit| limit - started.elapsed().as_secs_f64());
        if study.partial.is_some() || left.is_some_and(|l| l <= 0.0) {
            let limit = options.time_limit.unwrap_or_default();
            study
                .partial
                .get_or_insert_with(|| nullspace_analysis::Partial {
                    time_limit: limit,
                    not_done: Vec::new(),
                })
                .not_done
                .push("the certificate".into());
        } else {
            on(Step::Certificate);
            let c = CertifyOptions {
                seconds: left.map_or(c.seconds, |l| c.seconds.min(l / 2.0)),
                ..*c
            };
            study.certify(arm, &c)?;
        }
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
    /// Where the request came from, as the report quotes it.
    pub provenance: &'a str,
}

/// The study's summary with the arm's design, as `study.json` holds it.
///
/// # Errors
/// [`Error::Internal`] if the arm has no description (it always has).
pub fn summary<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    study: &Study<N>,
) -> Result<StudySummary, Error> {
    let design = arm
        .to_dh_arm()
        .map(|a| nullspace_analysis::DesignSummary::of(&a))
        .map_err(|e| Error::Internal {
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
/// [`Error::Write`] or [`Error::Plot`] for an unwritable `out`;
/// [`Error::Invalid`] (`report`) for a report without its figures.
pub fn write<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    study: &Study<N>,
    out: &Path,
    outputs: &Outputs<'_>,
) -> Result<Analysis, Error> {
    if outputs.report && !outputs.figures {
        return Err(Error::invalid(
            "report",
            "the report shows the figures: write them too",
        ));
    }
    output::create_dir(out)?;
    let summary = summary(arm, study)?;
    let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Internal {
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
            outputs.provenance,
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
