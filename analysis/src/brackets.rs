//! Where g changes sign along a traced loop (r = 1), independent of the trace's step: a
//! step with no sign change is halved on the manifold until a bound on dg/dl rules out a
//! pair of roots inside it.

use nalgebra::SVector;

use super::critical::{constraint, within_limits};
use super::manifold::{Manifold, TraceOptions, correct};
use super::{AnalysisError, Torus};
use nullspace_runtime::{PlanarArm, Tolerances};

/// How much |dg/dl| inside a step may exceed the larger of its two end values. For g
/// quadratic in arc length (the shape of a root pair about to appear) the largest |dg/dl|
/// is at an end, so 1 would do; 2 leaves room for the third-order term.
const SLOPE_MARGIN: f64 = 2.0;

/// A step with a sign change is halved down to this length before its secant point is
/// taken: Newton from it then reaches the root inside, not a neighbour (near the birth of
/// a pair, critical points are closer than a trace step).
const BRACKET: f64 = 1e-3;

/// Most halvings of one step: 2⁻⁴⁰ of a 0.05 step is below the roots' own accuracy.
const MAX_HALVINGS: usize = 40;

/// g and dg/dl = y·z at a point of a loop (z the unit tangent the loop is traced along).
#[derive(Clone, Copy, Debug)]
struct Sample<const N: usize> {
    q: SVector<f64, N>,
    g: f64,
    slope: f64,
}

/// The sample at q; `None` beyond a joint's limits, where the criterion is undefined.
fn sample<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
) -> Result<Option<Sample<N>>, AnalysisError> {
    let o = within_limits(constraint(arm, q, tol))?;
    Ok(o.map(|o| Sample {
        q: *q,
        g: o.g[0],
        slope: (o.y * o.z)[(0, 0)],
    }))
}

/// One guess (the secant point) for every root of g along the loop `m`, the closing step
/// of a closed loop included.
///
/// A step with a sign change is halved down to [`BRACKET`] (each half examined as below),
/// then its secant point taken. A step without a sign change of g can hide a pair of roots only if |dg/dl| reaches
/// (|g(a)| + |g(b)|)/h somewhere in it (g cannot fall to 0 and rise back faster); where
/// [`SLOPE_MARGIN`] times the larger end slope reaches that, the step is halved (its
/// midpoint corrected onto f(θ) = x) and both halves are examined. A step where g is
/// undefined at an end is skipped.
///
/// # Errors
/// [`AnalysisError::Eval`] where g is undefined for another reason than a joint limit
/// (a kinematic singularity on the loop).
pub(crate) fn root_guesses<
    const N: usize,
    const M: usize,
    const R: usize,
    A: PlanarArm<N, M, R>,
>(
    arm: &A,
    x: &SVector<f64, M>,
    m: &Manifold<N>,
    torus: &Torus<N>,
    tol: &Tolerances,
) -> Result<Vec<SVector<f64, N>>, AnalysisError> {
    let mut pts = m.points.clone();
    if m.stop == super::TraceStop::Closed {
        pts.push(m.points[0]);
    }
    let samples = pts
        .iter()
        .map(|q| sample(arm, q, tol))
        .collect::<Result<Vec<_>, _>>()?;
    let mut guesses = Vec::new();
    for pair in samples.windows(2) {
        if let [Some(a), Some(b)] = pair {
            halve(arm, x, torus, tol, a, b, MAX_HALVINGS, &mut guesses)?;
        }
    }
    Ok(guesses)
}

/// The guesses between a and b, halving while a root pair cannot be ruled out.
#[allow(clippy::too_many_arguments)] // one recursion's state; a struct would only rename it
fn halve<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    torus: &Torus<N>,
    tol: &Tolerances,
    a: &Sample<N>,
    b: &Sample<N>,
    halvings: usize,
    guesses: &mut Vec<SVector<f64, N>>,
) -> Result<(), AnalysisError> {
    let d = torus.difference(&b.q, &a.q);
    let h = d.norm();
    let secant = || a.q + d * (a.g / (a.g - b.g));
    let change = a.g == 0.0 || a.g.signum() != b.g.signum();
    if change && (h <= BRACKET || halvings == 0) {
        guesses.push(secant());
        return Ok(());
    }
    let bound = SLOPE_MARGIN * a.slope.abs().max(b.slope.abs()) * h;
    if !change && (a.g.abs() + b.g.abs() > bound || halvings == 0 || h == 0.0) {
        return Ok(());
    }
    let newton = TraceOptions::default().newton;
    // the corrector fails only at a kinematic singularity, where tracing stopped already
    let mid = correct(arm, x, &(a.q + d * 0.5), &(d / h), &newton)
        .map(|(q, _)| sample(arm, &q, tol))
        .transpose()?
        .flatten();
    let Some(mid) = mid else {
        if change {
            guesses.push(secant());
        }
        return Ok(());
    };
    halve(arm, x, torus, tol, a, &mid, halvings - 1, guesses)?;
    halve(arm, x, torus, tol, &mid, b, halvings - 1, guesses)
}
