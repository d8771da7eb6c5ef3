//! The objectives of `optimize`, each a deterministic function of the design for a
//! given task, and their weighted sums (`two_stage_margin + 0.1 * sfs_fraction`).

use nullspace_analysis::{
    HeldPath, MapOptions, Outcome, Slice, StudyPath, TorusMap, TrackOptions, invertible_workspace,
    sfs_fraction, two_stage,
};
use nullspace_interp::{ArmWork, Interpreted};
use nullspace_runtime::{JointKind, PlanarArm};

use crate::error::Error;

/// One objective, to be maximised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// The two-stage method (Section IV: the global maximum of H on the self-motion
    /// manifold of x_d(0), then the extended Jacobian method, Eq. 12) along the task: where
    /// it completes, the least distance to failure over the run, min over t of
    /// min(σ_min/σ_max of J, σ_min(ZᵀBZ)/σ_max(BZ) with an orthonormal Z), in (0, 1];
    /// where it fails, t_end − 1 ∈ [−1, 0): how far short of the end it stopped.
    TwoStageMargin,
    /// The length of the |x| interval the global-maximum start covers moving radially
    /// (the invertible workspace, an annulus for position tasks of all-revolute arms).
    InvertibleRange,
    /// The SFS fraction (where ZᵀBZ < 0, Eq. 10): of the θ2–θ3 grid for three revolute
    /// joints and a position task, else of GRID² fixed Halton points of the θ1-quotient.
    SfsFraction,
    /// H at the two-stage start: the global maximum of the criterion on the self-motion
    /// manifold of x_d(0). Differentiable in the design where that maximum is regular
    /// (its gradient is [`gradient_at`](super::gradient_at)'s), so the gradient method
    /// takes it.
    StartH,
}

impl Term {
    /// Every term, by name.
    pub const ALL: [(Term, &'static str); 4] = [
        (Term::TwoStageMargin, "two_stage_margin"),
        (Term::InvertibleRange, "invertible_range"),
        (Term::SfsFraction, "sfs_fraction"),
        (Term::StartH, "start_h"),
    ];

    /// Its name in an objective.
    pub fn name(self) -> &'static str {
        Term::ALL
            .iter()
            .find(|(t, _)| *t == self)
            .map_or("", |(_, n)| n)
    }
}

/// Each term's value for one design, in [`Term::ALL`] order (`None` where not asked for).
pub type Terms = [Option<f64>; 4];

/// A weighted sum of terms, Σ w_k · term_k.
///
/// # Example
/// ```
/// use nullspace_commands::optimize::{Objective, Term};
/// let o = Objective::parse("two_stage_margin + 0.1 * sfs_fraction").unwrap();
/// assert_eq!(o.terms, vec![(1.0, Term::TwoStageMargin), (0.1, Term::SfsFraction)]);
/// let e = Objective::parse("two_stage_margin + sfs").unwrap_err();
/// assert!(e.to_string().starts_with("objective: column 20: `sfs` is no objective"), "{e}");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// The weights and terms, in the order given.
    pub terms: Vec<(f64, Term)>,
}

impl Objective {
    /// Terms joined by `+` or `-`, each `NAME`, `W * NAME` or `NAME * W` with W a finite
    /// number.
    ///
    /// # Errors
    /// [`Error::Invalid`] (`objective`) with the column of what is wrong.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let bad = |at: usize, m: String| Error::invalid("objective", format!("column {at}: {m}"));
        let mut terms = Vec::new();
        let (mut sign, mut start) = (1.0, 0);
        let bytes: Vec<(usize, char)> = text.char_indices().collect();
        let mut pieces = Vec::new();
        for (i, c) in bytes.iter().copied().chain([(text.len(), '+')]) {
            // a sign after `e` belongs to the number (1e-3)
            let exponent = text[..i].ends_with(['e', 'E'])
                && text[..i.saturating_sub(1)].ends_with(|c: char| c.is_ascii_digit());
            if (c == '+' || c == '-') && !exponent {
                pieces.push((sign, start, &text[start..i]));
                sign = if c == '-' { -1.0 } else { 1.0 };
                start = i + 1;
            }
        }
        for (k, (sign, at, piece)) in pieces.into_iter().enumerate() {
            if piece.trim().is_empty() {
                // a leading sign leaves an empty first piece
                if k == 0 && at == 0 && text.trim_start().starts_with(['+', '-']) {
                    continue;
                }
                return Err(bad(at + 1, "a term is missing".into()));
            }
            let mut weight = sign;
            let mut term = None;
            let mut offset = at;
            for factor in piece.split('*') {
                let col = offset + factor.len() - factor.trim_start().len() + 1;
                offset += factor.len() + 1;
                let f = factor.trim();
                if let Some((t, _)) = Term::ALL.iter().find(|(_, n)| *n == f) {
                    if term.replace(*t).is_some() {
                        return Err(bad(col, "a term multiplies another".into()));
                    }
                } else if let Some(w) = f.parse::<f64>().ok().filter(|w| w.is_finite()) {
                    weight *= w;
                } else {
                    let names: Vec<&str> = Term::ALL.iter().map(|(_, n)| *n).collect();
                    return Err(bad(
                        col,
                        format!(
                            "`{f}` is no objective; the objectives: {}",
                            names.join(", ")
                        ),
                    ));
                }
            }
            let term = term.ok_or_else(|| bad(at + 1, "a weight without an objective".into()))?;
            terms.push((weight, term));
        }
        if terms.is_empty() {
            return Err(bad(1, "no objective".into()));
        }
        Ok(Self { terms })
    }

    /// Whether it reads `term`.
    pub fn uses(&self, term: Term) -> bool {
        self.terms.iter().any(|(_, t)| *t == term)
    }

    /// The weighted sum of the terms' values (in [`Term::ALL`] order).
    pub fn value(&self, values: &Terms) -> Option<f64> {
        self.terms.iter().try_fold(0.0, |sum, (w, t)| {
            let i = Term::ALL.iter().position(|(u, _)| u == t)?;
            Some(sum + w * values[i]?)
        })
    }
}

/// The task and settings every design is judged with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// The task path (its start is the two-stage method's target).
    pub path: StudyPath,
    /// For a pose task, the orientation held along it \[rad\].
    pub phi: f64,
    /// Side of the SFS grid, or √ of the Halton samples.
    pub grid: usize,
    /// The largest step of the tracker: the margin is a minimum over its steps.
    pub max_step: f64,
}

/// The terms' values for one design, on its arm type (`None` where not asked for).
pub(crate) struct Evaluate<'a> {
    pub objective: &'a Objective,
    pub task: &'a Task,
    pub reach: f64,
}

impl ArmWork for Evaluate<'_> {
    type Output = Result<Terms, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let mut out = [None; 4];
        let o = self.objective;
        let opts = TrackOptions {
            max_step: self.task.max_step,
            ..TrackOptions::default()
        };
        if o.uses(Term::TwoStageMargin) || o.uses(Term::InvertibleRange) {
            let path = HeldPath {
                path: self.task.path,
                phi: self.task.phi,
            };
            let (start, run) = two_stage(arm, &path, 10.0, &opts)?;
            out[3] = Some(start.h);
            out[0] = Some(if run.outcome == Outcome::Completed {
                run.samples
                    .iter()
                    .map(|s| s.sigma_j.min(nan_as_zero(s.algorithmic_margin)))
                    .fold(f64::INFINITY, f64::min)
                    .max(0.0)
            } else {
                run.t_end - 1.0
            });
            if o.uses(Term::InvertibleRange) {
                let w = invertible_workspace(arm, &start.theta, 1.5 * self.reach, &opts)?;
                out[1] = Some(w.outer.0 - w.inner.0);
            }
        }
        if o.uses(Term::StartH) && out[3].is_none() {
            out[3] = Some(global_maximum(arm, self.task)?.h);
        }
        if o.uses(Term::SfsFraction) {
            out[2] = Some(sfs(arm, self.task.grid, self.reach.max(1.0))?.0);
        }
        Ok(out)
    }
}

/// The two-stage method's start: the global maximum of H on the self-motion manifold of
/// x_d(0), with the paper's settings, as [`two_stage`] finds it.
pub(crate) fn global_maximum<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    task: &Task,
) -> Result<nullspace_analysis::CriticalPoint<N>, Error> {
    let path = HeldPath {
        path: task.path,
        phi: task.phi,
    };
    let x0: nullspace_runtime::SVector<f64, M> =
        nullspace_analysis::Trajectory::position(&path, 0.0);
    let options = nullspace_analysis::StudyOptions::paper(1.0 + x0.norm());
    nullspace_analysis::self_motion(arm, &x0, &options)?
        .points
        .into_iter()
        .find(|c| c.global_max)
        .ok_or_else(|| {
            Error::Analysis(nullspace_analysis::AnalysisError::InvalidOption(
                "the initial self-motion manifold has no maximum of H".into(),
            ))
        })
}

/// An undefined margin is no margin.
fn nan_as_zero(v: f64) -> f64 {
    if v.is_nan() { 0.0 } else { v }
}

/// The SFS fraction as `sweep` and [`Term::SfsFraction`] compute it, with the half
/// width of its 95 % interval where it is a quasi-Monte Carlo estimate (`None` for a map's).
pub(crate) fn sfs<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    grid: usize,
    span: f64,
) -> Result<(f64, Option<f64>), Error> {
    let kinds = arm.joint_kinds();
    let revolute = kinds.iter().all(|&k| k == JointKind::Revolute);
    if N == 3 && M == 2 && revolute {
        let opts = MapOptions {
            grid,
            ..MapOptions::default()
        };
        let map = TorusMap::compute(arm, Slice::theta23()?, &opts)?;
        return Ok((map.sfs_fraction(), None));
    }
    if kinds[0] != JointKind::Revolute {
        return Err(Error::invalid(
            "objective",
            "sfs_fraction needs a revolute base (the θ1-quotient)",
        ));
    }
    // as many samples as the map has cells
    let kinematic = MapOptions::default().kinematic;
    let e = sfs_fraction(arm, grid * grid, kinematic, span)?;
    Ok((e.fraction, Some(e.half_width)))
}
