//! `nullspace optimize`: which arm makes the two-stage method safe for a task. Design
//! variables (link lengths, offsets, parameters) within bounds, an objective over the
//! design ([`Objective`]), and Nelder–Mead (argmin) from restarts at Halton points of the
//! box, the restarts in parallel. Deterministic for a given seed.

use std::fmt::Write as _;
use std::sync::Mutex;

use argmin::core::{CostFunction, Executor};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::neldermead::NelderMead;
use argmin::solver::quasinewton::LBFGS;
use nullspace_analysis::{AnalysisError, StudyPath, halton, interrupt};
use nullspace_interp::description::Description;

use crate::analyze::{check_path, check_supported, reach, values, with_described_arm};
use crate::error::Error;

mod gradient;
mod objective;
mod output;
mod variables;

pub use gradient::gradient_at;
pub(crate) use objective::sfs;
pub use objective::{Objective, Task, Term, Terms};
pub use output::{Written, write};
pub use variables::{Knob, Variable, apply};

/// What to optimise: the variables, the objective, the task, the constraint on the total
/// length, and the search's budget. [`Request::default`] is the one set of defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The design variables, at least one.
    pub vary: Vec<Variable>,
    /// What to maximise.
    pub objective: Objective,
    /// The task every design is judged on.
    pub task: Task,
    /// At most this Σ|a_i|, if given.
    pub max_total_length: Option<f64>,
    /// The reach constraint: for an all-revolute arm, the whole path within
    /// |x| ≤ Σ|a_i| (a design too short to reach it otherwise scores by how far its run got).
    pub within_reach: bool,
    /// Nelder–Mead runs, each from its own Halton point of the box.
    pub restarts: usize,
    /// Iterations per run, at most.
    pub iterations: u64,
    /// Which Halton points start the runs (the sequence from this index on).
    pub seed: usize,
    /// How to search.
    pub method: Method,
}

/// The methods by name, as Python's `method=` takes them ([`crate::analyze::named`]).
pub const METHODS: &[(&str, Method, &str)] = &[
    (
        "nelder-mead",
        Method::NelderMead,
        "derivative-free, every objective",
    ),
    (
        "gradient",
        Method::Gradient,
        "L-BFGS on the design gradient of start_h",
    ),
];

/// How [`optimize`] searches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Nelder–Mead (derivative-free), for every objective.
    #[default]
    NelderMead,
    /// L-BFGS with the Moré–Thuente line search on the exact design gradient
    /// ([`gradient_at`]), for the differentiable objective `start_h`; the bounds through
    /// x = lo + (hi − lo)(1 − cos u)/2.
    Gradient,
}

impl Default for Request {
    fn default() -> Self {
        Self {
            vary: Vec::new(),
            objective: Objective {
                terms: vec![(1.0, Term::TwoStageMargin)],
            },
            task: Task {
                path: StudyPath::Circle(nullspace_analysis::Circle { r: 1.0, c: 3.0 }),
                phi: 0.0,
                grid: 32,
                max_step: 0.01,
            },
            max_total_length: None,
            within_reach: false,
            restarts: 4,
            iterations: 60,
            seed: 0,
            method: Method::NelderMead,
        }
    }
}

/// One evaluated design of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceRow {
    /// Which run (0-based).
    pub restart: usize,
    /// The evaluation's place in its run (0-based).
    pub evaluation: usize,
    /// The variables' values.
    pub x: Vec<f64>,
    /// The objective there: the weighted sum, or a penalty below −2 (see [`PENALTY`]).
    pub objective: f64,
}

/// The objective of a design that breaks a bound, the length constraint or (if asked
/// for) the reach constraint (for an all-revolute arm the path within |x| ≤ Σ|a_i|), or that
/// cannot be evaluated: below every attainable value (the margin's failure branch ends
/// at −1), less the violation, so that the search is led back.
pub const PENALTY: f64 = -2.0;

/// The search's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The best design found.
    pub design: Description,
    /// Its variables' values.
    pub x: Vec<f64>,
    /// Its objective.
    pub objective: f64,
    /// Each term's value there (`None` where the objective does not read it).
    pub terms: Terms,
    /// Every design evaluated, run by run.
    pub trace: Vec<TraceRow>,
}

/// The objective of one design with the variables at `x`, and its terms; [`PENALTY`]
/// less the violation outside the bounds or the length constraint, or where it cannot be
/// evaluated.
///
/// # Errors
/// For a request that no design can satisfy (variables named twice), and
/// [`AnalysisError::Interrupted`] once a watched flag is raised
/// ([`interrupt::watching`]).
pub fn objective_at(
    d: &Description,
    file: &str,
    request: &Request,
    x: &[f64],
) -> Result<(f64, Terms), Error> {
    let outside: f64 = request
        .vary
        .iter()
        .zip(x)
        .map(|(v, &x)| (v.lo - x).max(0.0) + (x - v.hi).max(0.0))
        .sum();
    let design = apply(d, &request.vary, x)?;
    let total = reach(&design);
    let over = request
        .max_total_length
        .map_or(0.0, |l| (total - l).max(0.0));
    // the reach constraint: an all-revolute arm reaches |x| ≤ Σ|a_i|, and the whole path
    // must lie inside (a prismatic joint's extension has no such bound)
    let revolute = design
        .spec
        .joints
        .iter()
        .all(|j| j.kind == nullspace_runtime::JointKind::Revolute);
    let beyond = if revolute && request.within_reach {
        (farthest(&request.task.path) - total).max(0.0)
    } else {
        0.0
    };
    let violation = outside + over + beyond;
    if violation > 0.0 || !x.iter().all(|v| v.is_finite()) {
        return Ok((PENALTY - violation, [None; 4]));
    }
    let work = objective::Evaluate {
        objective: &request.objective,
        task: &request.task,
        reach: total,
    };
    Ok(match with_described_arm(&design, file, work) {
        Ok(terms) => (request.objective.value(&terms).unwrap_or(PENALTY), terms),
        // a stop from outside (Ctrl-C in Python) ends the search, not just this design
        Err(Error::Analysis(AnalysisError::Interrupted)) => {
            return Err(AnalysisError::Interrupted.into());
        }
        Err(_) => (PENALTY, [None; 4]),
    })
}

/// The largest |x| along the path: a circle's centre distance plus its radius, a line's
/// farther end.
fn farthest(path: &StudyPath) -> f64 {
    match *path {
        StudyPath::Circle(c) => c.c.abs() + c.r.abs(),
        StudyPath::Line { from, to } => from[0].hypot(from[1]).max(to[0].hypot(to[1])),
    }
}

/// The request's own rules.
fn check(d: &Description, file: &str, request: &Request) -> Result<(), Error> {
    values(d, file)?;
    check_supported(d, file)?;
    if request.vary.is_empty() {
        return Err(Error::invalid("vary", "no variable: give at least one"));
    }
    apply(d, &request.vary, &vec![0.0; request.vary.len()])?;
    check_path(&request.task.path)?;
    if !request.task.phi.is_finite() {
        return Err(Error::invalid("phi", "not finite"));
    }
    if !crate::sweep::GRID.contains(&request.task.grid) {
        return Err(Error::invalid(
            "grid",
            format!("{} is not in {:?}", request.task.grid, crate::sweep::GRID),
        ));
    }
    if !(request.task.max_step > 0.0 && request.task.max_step <= 0.1) {
        return Err(Error::invalid("max_step", "give a step in (0, 0.1]"));
    }
    if let Some(l) = request.max_total_length
        && !(l.is_finite() && l > 0.0)
    {
        return Err(Error::invalid(
            "max_total_length",
            format!("{l}: give a positive length"),
        ));
    }
    if request.method == Method::Gradient {
        gradient::smooth_weight(request)?;
    }
    if !(1..=64).contains(&request.restarts) {
        return Err(Error::invalid("restarts", "give 1 to 64 runs"));
    }
    if !(1..=10_000).contains(&request.iterations) {
        return Err(Error::invalid("iterations", "give 1 to 10000 per run"));
    }
    Ok(())
}

/// One Nelder–Mead run's problem: the variables scaled to [0, 1], each evaluation traced.
struct Problem<'a> {
    d: &'a Description,
    file: &'a str,
    request: &'a Request,
    /// Each evaluation: the variables, the objective and its terms.
    trace: &'a Mutex<Vec<(Vec<f64>, f64, Terms)>>,
    /// The error that ended the run, if one did (argmin's own type would lose it).
    failed: &'a Mutex<Option<Error>>,
}

impl Problem<'_> {
    /// The variables at `u`: scaled to [0, 1] for Nelder–Mead; through
    /// (1 − cos u)/2 for the gradient method, so that every u is inside the bounds.
    fn x(&self, u: &[f64]) -> Vec<f64> {
        let smooth = self.request.method == Method::Gradient;
        self.request
            .vary
            .iter()
            .zip(u)
            .map(|(v, &u)| v.at(if smooth { (1.0 - u.cos()) / 2.0 } else { u }))
            .collect()
    }

    /// Keeps the first error (argmin's own type would lose it).
    fn fail(&self, e: &Error) {
        if let Ok(mut f) = self.failed.lock() {
            f.get_or_insert(match e {
                Error::Analysis(AnalysisError::Interrupted) => AnalysisError::Interrupted.into(),
                other => Error::Internal {
                    step: "the design search",
                    detail: other.to_string(),
                },
            });
        }
    }
}

impl argmin::core::Gradient for Problem<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, u: &Vec<f64>) -> Result<Vec<f64>, argmin::core::Error> {
        let x = self.x(u);
        let g = match gradient_at(self.d, self.file, self.request, &x) {
            Ok((_, g)) => g,
            // a design the analysis cannot take has no slope: the line search backs off
            Err(Error::Analysis(AnalysisError::Interrupted)) => {
                let e = AnalysisError::Interrupted.into();
                self.fail(&e);
                return Err(argmin::core::Error::msg("interrupted"));
            }
            Err(_) => vec![0.0; x.len()],
        };
        // d(−objective)/du through x = lo + (hi − lo)(1 − cos u)/2
        Ok(self
            .request
            .vary
            .iter()
            .zip(u)
            .zip(g)
            .map(|((v, &u), g)| -g * (v.hi - v.lo) * u.sin() / 2.0)
            .collect())
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let x = self.x(u);
        let (value, terms) =
            objective_at(self.d, self.file, self.request, &x).inspect_err(|e| self.fail(e))?;
        if let Ok(mut t) = self.trace.lock() {
            t.push((x, value, terms));
        }
        // argmin minimises
        Ok(-value)
    }
}

/// The first simplex of run `k`: its Halton point of the unit box and one vertex a fifth
/// of the box along each axis (inward where that would leave it).
fn simplex(dims: usize, point: usize) -> Vec<Vec<f64>> {
    let k = u32::try_from(point + 1).unwrap_or(u32::MAX);
    let centre: Vec<f64> = (0..dims).map(|i| halton(k, i)).collect();
    let mut out = vec![centre.clone()];
    for i in 0..dims {
        let mut v = centre.clone();
        v[i] += if v[i] + 0.2 <= 1.0 { 0.2 } else { -0.2 };
        out.push(v);
    }
    out
}

/// Maximises the request's objective over its variables.
///
/// # Errors
/// [`Error::Invalid`] naming the field of a request no search can run; as
/// [`with_described_arm`] for an arm no instantiation takes.
///
/// # Example
/// ```
/// use nullspace_commands::optimize::{Request, Variable, optimize};
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let request = Request {
///     vary: vec![Variable::parse(&d, "a3=1.5:3").unwrap()],
///     restarts: 1,
///     iterations: 8,
///     ..Request::default()
/// };
/// let best = optimize(&d, "paper.toml", &request).unwrap();
/// assert!(best.objective > 0.0); // the two-stage method completes the circle
/// assert!((1.5..=3.0).contains(&best.x[0]));
/// ```
pub fn optimize(d: &Description, file: &str, request: &Request) -> Result<Optimum, Error> {
    check(d, file, request)?;
    let dims = request.vary.len();
    let runs = interrupt::map(request.restarts, |k| {
        let (trace, failed) = (Mutex::new(Vec::new()), Mutex::new(None));
        let problem = Problem {
            d,
            file,
            request,
            trace: &trace,
            failed: &failed,
        };
        let internal = |e: argmin::core::Error| Error::Internal {
            step: "the design search",
            detail: e.to_string(),
        };
        let start = simplex(dims, request.seed + k);
        let run = match request.method {
            Method::NelderMead => {
                let solver = NelderMead::new(start)
                    .with_sd_tolerance(1e-7)
                    .map_err(internal)?;
                Executor::new(problem, solver)
                    .configure(|s| s.max_iters(request.iterations))
                    .run()
                    .map(drop)
            }
            Method::Gradient => {
                // the simplex's first vertex, through x's (1 − cos u)/2
                let u0: Vec<f64> = start[0].iter().map(|h| (1.0 - 2.0 * h).acos()).collect();
                let line = MoreThuenteLineSearch::new();
                let solver = LBFGS::new(line, 5)
                    .with_tolerance_grad(1e-9)
                    .map_err(internal)?;
                let run = Executor::new(problem, solver)
                    .configure(|s| s.param(u0).max_iters(request.iterations))
                    .run()
                    .map(drop);
                // a line search that finds no better point ends the run: what it
                // evaluated is the trace
                run.or_else(|e| {
                    if trace.lock().is_ok_and(|t| !t.is_empty()) {
                        Ok(())
                    } else {
                        Err(e)
                    }
                })
            }
        };
        if let Some(e) = failed.into_inner().ok().flatten() {
            return Err(e);
        }
        run.map_err(internal)?;
        Ok(trace.into_inner().unwrap_or_default())
    })?;
    let (mut trace, mut best) = (Vec::<TraceRow>::new(), None::<(usize, Terms)>);
    for (restart, run) in runs.into_iter().enumerate() {
        let evaluations = run?;
        for (evaluation, (x, objective, terms)) in evaluations.into_iter().enumerate() {
            // the best evaluation of all (the first of equals, so the order of runs
            // decides ties), its terms kept so that it is not evaluated again
            if best.is_none_or(|(b, _)| objective > trace[b].objective) {
                best = Some((trace.len(), terms));
            }
            trace.push(TraceRow {
                restart,
                evaluation,
                x,
                objective,
            });
        }
    }
    let (at, terms) = best.ok_or(Error::Internal {
        step: "the design search",
        detail: "no design was evaluated".into(),
    })?;
    let (x, objective) = (trace[at].x.clone(), trace[at].objective);
    Ok(Optimum {
        design: apply(d, &request.vary, &x)?,
        x,
        objective,
        terms,
        trace,
    })
}

/// The trace as CSV: run, evaluation, the variables by name, the objective.
///
/// # Example
/// ```
/// use nullspace_commands::optimize::{TraceRow, trace_csv};
/// let rows = [TraceRow { restart: 0, evaluation: 0, x: vec![2.0], objective: 0.25 }];
/// assert_eq!(trace_csv(&["a3"], &rows), "restart,evaluation,a3,objective\n0,0,2,0.25\n");
/// ```
pub fn trace_csv(names: &[&str], rows: &[TraceRow]) -> String {
    let mut s = format!("restart,evaluation,{},objective\n", names.join(","));
    for r in rows {
        let x: Vec<String> = r.x.iter().map(f64::to_string).collect();
        let _ = writeln!(
            s,
            "{},{},{},{}",
            r.restart,
            r.evaluation,
            x.join(","),
            r.objective
        );
    }
    s
}
