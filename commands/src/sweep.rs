//! `nullspace sweep`: a grid of designs over link lengths, for any arm `analyze` takes;
//! for each, the SFS fraction (of the θ2–θ3 torus for three revolute joints and a
//! position task, of the whole θ1-quotient by quasi-Monte Carlo otherwise) and the
//! two-stage method on the circle, as CSV.

use std::fmt::Write as _;

use nullspace_analysis::{Circle, HeldPath, Outcome, StudyPath, TrackOptions, two_stage};
use nullspace_codegen::spec::Value;
use rayon::prelude::*;

use crate::analyze::{check_path, check_supported, reach, values, with_described_arm};
use crate::error::Error;
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, Interpreted};

/// Grid sides a sweep takes: per design, GRID² map cells or quasi-Monte Carlo samples.
pub const GRID: std::ops::RangeInclusive<usize> = 8..=1024;

/// Lengths one link takes in a sweep: `count` evenly spaced from `lo` to `hi`.
///
/// # Example
/// ```
/// use nullspace_commands::sweep::LinkRange;
/// assert_eq!(LinkRange::new(1, 1.0, 2.0, 3).unwrap().values(), vec![1.0, 1.5, 2.0]);
/// assert!(LinkRange::new(2, 3.0, 1.0, 5).unwrap_err().contains("LO (3) is above HI (1)"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkRange {
    /// 1-based link index.
    pub link: usize,
    /// Smallest length.
    pub lo: f64,
    /// Largest length.
    pub hi: f64,
    /// Number of lengths.
    pub count: usize,
}

impl LinkRange {
    /// A range, checked: a link numbered from 1, finite ends in order, 1 to 1000 lengths
    /// (one only where the ends are equal).
    ///
    /// # Errors
    /// What is wrong, in words.
    pub fn new(link: usize, lo: f64, hi: f64, count: usize) -> Result<Self, String> {
        if link == 0 {
            return Err("links are numbered from 1 (base) to n (tip)".into());
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(format!("the lengths {lo} and {hi} must be finite"));
        }
        if lo > hi {
            return Err(format!("LO ({lo}) is above HI ({hi})"));
        }
        if count == 0 || count > 1000 {
            return Err(format!("COUNT must be 1 to 1000, got {count}"));
        }
        if count == 1 && lo != hi {
            return Err("COUNT = 1 needs LO = HI".into());
        }
        Ok(Self {
            link,
            lo,
            hi,
            count,
        })
    }

    /// The lengths.
    ///
    /// # Example
    /// ```
    /// use nullspace_commands::sweep::LinkRange;
    /// assert_eq!(LinkRange { link: 1, lo: 1.0, hi: 2.0, count: 3 }.values(), vec![1.0, 1.5, 2.0]);
    /// ```
    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.lo];
        }
        (0..self.count)
            .map(|i| self.lo + (self.hi - self.lo) * i as f64 / (self.count - 1) as f64)
            .collect()
    }
}

/// What to sweep: the links' ranges, the circle of the two-stage method, a pose task's
/// orientation and the grid of the SFS fraction. [`Request::default`] is the one set of
/// defaults (the command line's).
///
/// # Example
/// ```
/// let r = nullspace_commands::sweep::Request::default();
/// assert_eq!((r.grid, r.phi, r.links.len()), (64, 0.0, 0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The ranges, at most one per link.
    pub links: Vec<LinkRange>,
    /// The circle (its start is the two-stage method's target).
    pub circle: Circle,
    /// For a pose task, the orientation held along the circle \[rad\].
    pub phi: f64,
    /// Side of the θ2–θ3 grid of the SFS fraction (three revolute joints, position task);
    /// otherwise GRID² quasi-Monte Carlo samples of the θ1-quotient ([`GRID`]).
    pub grid: usize,
}

impl Default for Request {
    fn default() -> Self {
        Self {
            links: Vec::new(),
            circle: Circle { r: 1.0, c: 3.0 },
            phi: 0.0,
            grid: 64,
        }
    }
}

/// The most designs one sweep runs.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// use nullspace_commands::sweep::LinkRange;
/// let wide = LinkRange { link: 1, lo: 1.0, hi: 2.0, count: 1000 };
/// let too_many = [wide, LinkRange { link: 2, ..wide }];
/// assert!(nullspace_commands::sweep::designs(&d, &too_many).is_err()); // 10⁶ > MAX_DESIGNS
/// ```
pub const MAX_DESIGNS: usize = 100_000;

/// One design's result.
///
/// # Example
/// ```
/// use nullspace_commands::sweep::{Row, csv};
/// // A design without a result keeps its columns, the error last and quoted if need be.
/// let failed = Row { lengths: vec![2.5, 2.5, 2.0], sfs_fraction: Some(0.55), sfs_half_width: None,
///     start_h: None, outcome: None, t_end: None, closed: None, error: Some("unreachable, x = 9".into()) };
/// assert_eq!(csv(&[failed]).lines().nth(1), Some("0,2.5,2.5,2,0.55,,,,,,\"unreachable, x = 9\""));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Link lengths, base to tip.
    pub lengths: Vec<f64>,
    /// Share of the torus where ZᵀBZ < 0.
    pub sfs_fraction: Option<f64>,
    /// Half the 95 % interval of a quasi-Monte Carlo `sfs_fraction` (`None` for a map's).
    pub sfs_half_width: Option<f64>,
    /// H at the two-stage start (the global maximum on the first manifold).
    pub start_h: Option<f64>,
    /// How the extended Jacobian run from there ended.
    pub outcome: Option<Outcome>,
    /// Task time reached.
    pub t_end: Option<f64>,
    /// Whether the joint path closed.
    pub closed: Option<bool>,
    /// Why the design has no result, if it has none.
    pub error: Option<String>,
}

/// The designs: every combination of the swept lengths, others as described.
///
/// # Errors
/// [`Error::Invalid`] (`links`) for a link index past the tip, a link given twice or too many designs.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// use nullspace_commands::sweep::LinkRange;
/// let links = [LinkRange { link: 1, lo: 1.0, hi: 2.0, count: 3 }, LinkRange { link: 3, lo: 0.5, hi: 0.5, count: 1 }];
/// let all = nullspace_commands::sweep::designs(&d, &links).unwrap();
/// assert_eq!(all.len(), 3);
/// ```
pub fn designs(d: &Description, links: &[LinkRange]) -> Result<Vec<Description>, Error> {
    let n = d.spec.n();
    let mut seen = vec![false; n];
    let mut total = 1usize;
    for l in links {
        if l.link > n {
            return Err(Error::invalid(
                "links",
                format!("link {}: the arm has links 1 to {n}", l.link),
            ));
        }
        if std::mem::replace(&mut seen[l.link - 1], true) {
            return Err(Error::invalid(
                "links",
                format!("link {} is given twice", l.link),
            ));
        }
        total = total.saturating_mul(l.count);
    }
    if total > MAX_DESIGNS {
        return Err(Error::invalid(
            "links",
            format!("{total} designs: at most {MAX_DESIGNS} per sweep"),
        ));
    }
    let mut out = vec![d.clone()];
    for l in links {
        out = out
            .into_iter()
            .flat_map(|base| {
                l.values().into_iter().map(move |a| {
                    let mut x = base.clone();
                    x.spec.joints[l.link - 1].a = Value::Const(a);
                    x
                })
            })
            .collect();
    }
    Ok(out)
}

/// One design's SFS fraction and two-stage run, on its arm type.
struct Design<'a> {
    circle: &'a Circle,
    phi: f64,
    grid: usize,
    span: f64,
    row: &'a mut Row,
}

impl ArmWork for Design<'_> {
    type Output = Result<(), Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        // an arm without the θ1-quotient (a prismatic base) has no SFS fraction here
        if nullspace_runtime::PlanarArm::joint_kinds(arm)[0]
            == nullspace_runtime::JointKind::Revolute
        {
            let (fraction, half_width) = crate::optimize::sfs(arm, self.grid, self.span)?;
            self.row.sfs_fraction = Some(fraction);
            self.row.sfs_half_width = half_width;
        }
        let path = HeldPath {
            path: StudyPath::Circle(*self.circle),
            phi: self.phi,
        };
        let (start, run) = two_stage(arm, &path, 10.0, &TrackOptions::default())?;
        self.row.start_h = Some(start.h);
        self.row.outcome = Some(run.outcome);
        self.row.t_end = Some(run.t_end);
        self.row.closed = run.closed;
        Ok(())
    }
}

/// One design: the row [`sweep`] gives the arm `d` (its SFS fraction and the two-stage
/// run along `request`'s circle; `request.links` is not read). A front end that spreads a
/// sweep's designs itself (Python on a Dask cluster) calls this once per design.
///
/// # Errors
/// As [`sweep`] for the circle, `phi` and `grid`; what fails in the design itself is in
/// the row's `error`.
///
/// # Example
/// ```
/// use nullspace_commands::sweep::{design, Request};
/// let d = nullspace_interp::description::parse("arm.toml",
///     "[[joint]]\nkind = \"revolute\"\na = 3.0\n[[joint]]\nkind = \"revolute\"\na = 2.5\n[[joint]]\nkind = \"revolute\"\na = 2.0\n").unwrap();
/// let row = design(&d, "arm.toml", &Request { grid: 16, ..Default::default() }).unwrap();
/// assert_eq!((row.lengths, row.outcome), (vec![3.0, 2.5, 2.0], Some(nullspace_analysis::Outcome::Completed)));
/// ```
pub fn design(d: &Description, file: &str, request: &Request) -> Result<Row, Error> {
    check(request)?;
    Ok(evaluate(
        d,
        file,
        &request.circle,
        request.phi,
        request.grid,
    ))
}

/// The request's own rules: a finite `phi`, a circle of positive radius, `grid` in [`GRID`].
fn check(request: &Request) -> Result<(), Error> {
    if !request.phi.is_finite() {
        return Err(Error::invalid(
            "phi",
            format!("{} is not finite", request.phi),
        ));
    }
    check_path(&StudyPath::Circle(request.circle))?;
    if !GRID.contains(&request.grid) {
        return Err(Error::invalid(
            "grid",
            format!("{} is not in {GRID:?}", request.grid),
        ));
    }
    Ok(())
}

fn evaluate(d: &Description, file: &str, circle: &Circle, phi: f64, grid: usize) -> Row {
    let values = d.parameter_values().unwrap_or_default();
    let lengths = d.joints_with(&values).iter().map(|j| j.a).collect();
    let mut row = Row {
        lengths,
        sfs_fraction: None,
        sfs_half_width: None,
        start_h: None,
        outcome: None,
        t_end: None,
        closed: None,
        error: None,
    };
    let work = Design {
        circle,
        phi,
        grid,
        span: reach(d).max(1.0),
        row: &mut row,
    };
    if let Err(e) = with_described_arm(d, file, work) {
        row.error = Some(e.to_string());
    }
    row
}

/// Runs every design of `request` in parallel, in order of the grid, calling `done` as
/// each finishes (from the worker threads).
///
/// # Errors
/// [`Error::Invalid`] for no link, a `phi` that is not finite or a `grid` outside
/// [`GRID`]; as [`designs`]; a design that fails has its error in its row instead.
///
/// # Example
/// ```
/// use nullspace_commands::sweep::{LinkRange, Request, sweep};
/// let d = nullspace_interp::description::parse("arm.toml", "
/// [[joint]]
/// kind = \"revolute\"
/// a = 3.0
/// [[joint]]
/// kind = \"revolute\"
/// a = 2.5
/// [[joint]]
/// kind = \"revolute\"
/// a = 2.0
/// ").unwrap();
/// let links = vec![LinkRange { link: 3, lo: 1.8, hi: 2.0, count: 2 }];
/// let rows = sweep(&d, "arm.toml", &Request { links, grid: 16, ..Default::default() }, &|| {}).unwrap();
/// assert_eq!(rows.len(), 2);
/// assert_eq!(rows[1].outcome, Some(nullspace_analysis::Outcome::Completed)); // the paper's design
/// ```
pub fn sweep(
    d: &Description,
    file: &str,
    request: &Request,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, Error> {
    if request.links.is_empty() {
        return Err(Error::invalid("links", "no link to sweep"));
    }
    check(request)?;
    // Fail early on an arm no design of which the sweep can take (nothing is built).
    values(d, file)?;
    check_supported(d, file)?;
    let all = designs(d, &request.links)?;
    Ok(all
        .par_iter()
        .map(|x| {
            let row = evaluate(x, file, &request.circle, request.phi, request.grid);
            done();
            row
        })
        .collect())
}

/// The CSV: a header, then one line per design.
///
/// # Example
/// ```
/// use nullspace_commands::sweep::{Row, csv};
/// use nullspace_analysis::Outcome;
/// let row = Row { lengths: vec![3.0, 2.5, 2.0], sfs_fraction: Some(0.5), sfs_half_width: None,
///     start_h: Some(8.6), outcome: Some(Outcome::Completed), t_end: Some(1.0), closed: Some(true), error: None };
/// let text = csv(&[row]);
/// assert_eq!(text.lines().nth(1), Some("0,3,2.5,2,0.5,,8.6,completed,1,true,"));
/// ```
pub fn csv(rows: &[Row]) -> String {
    let n = rows.first().map_or(0, |r| r.lengths.len());
    let mut s = String::from("design");
    for k in 1..=n {
        let _ = write!(s, ",a{k}");
    }
    s.push_str(",sfs_fraction,sfs_half_width,two_stage_start_h,two_stage_outcome,two_stage_t_end,closed,error\n");
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(s, "{i}");
        for a in &r.lengths {
            let _ = write!(s, ",{a}");
        }
        let error = r.error.as_deref().unwrap_or("").replace('"', "'");
        let error = if error.contains(',') || error.contains('\n') {
            format!("\"{error}\"")
        } else {
            error
        };
        let _ = writeln!(
            s,
            ",{},{},{},{},{},{},{error}",
            opt(r.sfs_fraction),
            opt(r.sfs_half_width),
            opt(r.start_h),
            r.outcome.map_or(String::new(), |o| o.name().to_string()),
            opt(r.t_end),
            r.closed.map_or(String::new(), |b| b.to_string()),
        );
    }
    s
}
