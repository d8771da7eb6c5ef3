//! One direction's walk along an algorithmic curve: pseudo-arclength continuation, the
//! tangent the null vector of [g ; det]'s Jacobian, the corrector Newton in the hyperplane
//! normal to it; and the cubic Hermite arcs between its points.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, SVector};

use super::CurveEnd;
use super::CurveOptions;
use crate::quotient::{self, KINEMATIC_GATE};
use crate::{AnalysisError, Torus};
use nullspace_runtime::{PlanarArm, minors};

/// The most a step may turn the tangent, in radians, per unit of the step option: so that
/// halving the step halves the turns too, where the curvature holds the steps short.
pub(super) const MAX_TURN: f64 = 2.0;

/// A walk whose steps of the last `CRAWL_WINDOW` average less than `CRAWL_FRACTION` of
/// the step option ends there, as one whose corrector fails: next to a kinematic
/// singularity a walk can creep on at 1e-7 a step, above the smallest step, for the
/// whole step limit (a 5R pose arm's did, for minutes).
const CRAWL_WINDOW: usize = 1000;
const CRAWL_FRACTION: f64 = 1e-3;

/// θ with its first coordinate (θ1) 0 and the others from v.
pub(super) fn lift<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i == 0 { 0.0 } else { v[i - 1] })
}

/// θ2, …, θn of q.
pub(super) fn drop_base<const N: usize>(q: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_iterator(N - 1, q.iter().skip(1).copied())
}

/// The unit null vector of the (k − 1) × k `jac`: turned towards `along` when given
/// (from the bordered system [jac; alongᵀ] t = e_k), else the eigenvector of jacᵀjac of
/// least eigenvalue.
pub(super) fn null_vector<const N: usize>(
    jac: &DMatrix<f64>,
    along: Option<&SVector<f64, N>>,
) -> Option<SVector<f64, N>> {
    let k = jac.ncols();
    let t = match along {
        Some(u) => {
            let mut e = DVector::zeros(k);
            e[k - 1] = 1.0;
            bordered(jac, &drop_base(u)).lu().solve(&e)?
        }
        None => {
            let eig = (jac.transpose() * jac).symmetric_eigen();
            eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned()
        }
    };
    let n = t.norm();
    (n.is_finite() && n > 0.0).then(|| lift(&(t / n)))
}

/// [jac; uᵀ]: square.
fn bordered(jac: &DMatrix<f64>, u: &DVector<f64>) -> DMatrix<f64> {
    let k = jac.ncols();
    let mut a = jac.clone().insert_row(k - 1, 0.0);
    a.set_row(k - 1, &u.transpose());
    a
}

/// Why [`correct`] found no point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Miss {
    /// An iterate came within the gate of a kinematic singularity.
    Singular,
    /// Newton did not contract.
    Diverged,
}

/// Newton on [g ; det ; t·(q − p)] = 0 from p: the curve's point in the hyperplane through
/// p normal to t, the equations' Jacobian there and the iterations taken.
pub(super) fn correct<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, DMatrix<f64>, usize), Miss> {
    let system = |q: &SVector<f64, N>| {
        quotient::system(arm, q).ok_or(
            if minors::kinematic_ratio(&arm.jacobian(q)) < KINEMATIC_GATE {
                Miss::Singular
            } else {
                Miss::Diverged
            },
        )
    };
    let mut q = *p;
    let t = &drop_base(t);
    let mut last = f64::INFINITY;
    for it in 1..=10 {
        let (r, jac) = system(&q)?;
        let rhs = -r.clone().insert_row(r.len(), t.dot(&drop_base(&(q - p))));
        let dq = bordered(&jac, t).lu().solve(&rhs).ok_or(Miss::Diverged)?;
        let len = dq.norm();
        if it > 2 && len > 0.5 * last {
            return Err(Miss::Diverged);
        }
        q += lift::<N>(&dq);
        last = len;
        if len <= 1e-12 * (1.0 + q.norm()) {
            let (r, jac) = system(&q)?;
            return if r.norm() <= 1e-8 * (1.0 + jac.norm()) {
                Ok((q, jac, it))
            } else {
                Err(Miss::Diverged)
            };
        }
    }
    Err(Miss::Diverged)
}

/// The tangents' length for the cubic Hermite arc from p to q with unit tangents t, u:
/// c / cos²(θ/4) for a chord c and a turn θ, with which the cubic follows a circular arc
/// to O(θ⁶) (the chord alone, to O(θ⁴)).
pub(super) fn handle<const N: usize>(
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
    q: &SVector<f64, N>,
    u: &SVector<f64, N>,
) -> f64 {
    let turn = t.dot(u).clamp(-1.0, 1.0).acos();
    (q - p).norm() / (turn / 4.0).cos().powi(2)
}

/// The length of the cubic Hermite arc from p to q with unit tangents t, u (3-point
/// Gauss–Legendre), the curve's own to far less than the chord's O(h³) a step.
fn hermite_length<const N: usize>(
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
    q: &SVector<f64, N>,
    u: &SVector<f64, N>,
) -> f64 {
    let chord = q - p;
    let m = handle(p, t, q, u);
    let speed = |s: f64| {
        (chord * (6.0 * s - 6.0 * s * s)
            + t * (m * (3.0 * s * s - 4.0 * s + 1.0))
            + u * (m * (3.0 * s * s - 2.0 * s)))
            .norm()
    };
    let a = (0.6f64).sqrt() / 2.0;
    (5.0 * speed(0.5 - a) + 8.0 * speed(0.5) + 5.0 * speed(0.5 + a)) / 18.0
}

/// Where the point s from a chord's start falls along the chord d (0 at its start, 1 at
/// its end), and how far it lies from the chord's line.
fn along_chord<const N: usize>(s: &SVector<f64, N>, d: &SVector<f64, N>) -> (f64, f64) {
    let lambda = s.dot(d) / d.dot(d);
    (lambda, (s - d * lambda).norm())
}

/// The walk's points by cell of the torus (two steps wide): where a walk that comes back
/// onto itself other than through its start is caught, so that it ends rather than
/// circling until the step limit.
struct Visited<const N: usize> {
    torus: Torus<N>,
    /// The step: every chord's ends lie within it of any point on the chord.
    step: f64,
    cells: HashMap<[i64; N], Vec<usize>>,
}

impl<const N: usize> Visited<N> {
    fn cell(&self, x: f64) -> i64 {
        (x / (2.0 * self.step)).floor() as i64
    }

    fn insert(&mut self, i: usize, q: &SVector<f64, N>) {
        let q = self.torus.wrap(q);
        let key = std::array::from_fn(|k| self.cell(q[k]));
        self.cells.entry(key).or_default().push(i);
    }

    /// The points in the cells the box of a step about q meets (at most two a coordinate).
    fn near(&self, q: &SVector<f64, N>) -> Vec<usize> {
        let q = self.torus.wrap(q);
        // (θ1 is 0 throughout)
        let span: [(i64, i64); N] = std::array::from_fn(|k| {
            let h = if k == 0 { 0.0 } else { self.step };
            (self.cell(q[k] - h), self.cell(q[k] + h))
        });
        let mut found = Vec::new();
        for mask in 0..1usize << N {
            if (0..N).any(|k| mask >> k & 1 == 1 && span[k].0 == span[k].1) {
                continue;
            }
            let key = std::array::from_fn(|k| {
                if mask >> k & 1 == 1 {
                    span[k].1
                } else {
                    span[k].0
                }
            });
            found.extend(self.cells.get(&key).into_iter().flatten());
        }
        found
    }

    /// Whether qn, going along u, lies on a chord of `w` at least `behind` of arc back.
    fn passed(&self, w: &Walk<N>, qn: &SVector<f64, N>, u: &SVector<f64, N>, behind: f64) -> bool {
        let now = w.arc[w.arc.len() - 1];
        self.near(qn).into_iter().any(|j| {
            let Some(next) = w.points.get(j + 1) else {
                return false;
            };
            let s = self.torus.difference(qn, &w.points[j]);
            let d = next - w.points[j];
            let (lambda, off) = along_chord(&s, &d);
            now - w.arc[j + 1] > behind
                && (0.0..=1.0).contains(&lambda)
                && off < 0.1 * d.norm()
                && w.tangents[j].dot(u) > 0.0
        })
    }
}

/// One direction's walk along a curve.
pub(super) struct Walk<const N: usize> {
    pub(super) points: Vec<SVector<f64, N>>,
    pub(super) tangents: Vec<SVector<f64, N>>,
    pub(super) arc: Vec<f64>,
    /// `None` when it came back to the start.
    pub(super) end: Option<CurveEnd>,
}

/// Walks from `start` along `t0` until the curve closes (if `close`) or ends.
///
/// # Errors
/// [`AnalysisError::Interrupted`] on Ctrl-C or past the study's deadline.
pub(super) fn walk<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    start: &SVector<f64, N>,
    t0: &SVector<f64, N>,
    options: &CurveOptions,
    close: bool,
) -> Result<Walk<N>, AnalysisError> {
    let torus = Torus::of_arm(arm);
    let mut w = Walk {
        points: vec![*start],
        tangents: vec![*t0],
        arc: vec![0.0],
        end: Some(CurveEnd::StepLimit),
    };
    let (mut q, mut t) = (*start, *t0);
    let mut h = options.step;
    let max_turn = MAX_TURN * options.step;
    let mut left = false;
    let mut visited = Visited {
        torus,
        step: options.step,
        cells: HashMap::new(),
    };
    visited.insert(0, start);
    // the step count and the arc at the start of the window
    let mut crawl = (0, 0.0);
    for _ in 0..options.max_steps {
        crate::interrupt::check()?;
        let attempt = |h: f64, turn: f64| {
            let p = q + t * h;
            let (qn, jac, it) = correct(arm, &p, &t)?;
            let tn = null_vector(&jac, Some(&t)).ok_or(Miss::Diverged)?;
            // turned little and landed near the prediction
            if tn.dot(&t) > turn.cos() && (qn - p).norm() < 0.25 * h {
                Ok((qn, tn, it))
            } else {
                Err(Miss::Diverged)
            }
        };
        let next = loop {
            match attempt(h, max_turn) {
                Ok(step) => break Some(step),
                // a symmetric curve can pass through a kinematic singularity (a point
                // where Z is undefined): step over it, with a longer step
                Err(Miss::Singular) => {
                    let over = (1..=4)
                        .map(|j| h * f64::from(1 << j))
                        .take_while(|&l| l <= 4.0 * options.step)
                        .find_map(|l| attempt(l, 4.0 * max_turn).ok());
                    if over.is_some() {
                        break over;
                    }
                }
                Err(Miss::Diverged) => {}
            }
            h *= 0.5;
            if h < options.min_step {
                break None;
            }
        };
        let Some((qn, tn, it)) = next else {
            w.end = Some(failure(arm, &q));
            return Ok(w);
        };
        let arc = w.arc[w.arc.len() - 1];
        if close && left {
            // back at the start on the torus: it lies on this step's chord
            let s = torus.difference(start, &q);
            let d = qn - q;
            let (lambda, off) = along_chord(&s, &d);
            if (-1e-9..=1.0 + 1e-9).contains(&lambda) && off < 0.1 * d.norm() && t.dot(t0) > 0.0 {
                let end = q + s;
                w.arc.push(arc + hermite_length(&q, &t, &end, t0));
                w.points.push(end);
                w.tangents.push(*t0);
                w.end = None;
                return Ok(w);
            }
        }
        if visited.passed(&w, &qn, &tn, 4.0 * options.step) {
            w.end = Some(CurveEnd::Rejoined);
            return Ok(w);
        }
        w.arc.push(arc + hermite_length(&q, &t, &qn, &tn));
        left |= torus.distance(&qn, start) > 2.0 * (qn - q).norm();
        if it <= 3 {
            h = (1.5 * h).min(options.step);
        }
        visited.insert(w.points.len(), &qn);
        w.points.push(qn);
        w.tangents.push(tn);
        (q, t) = (qn, tn);
        let (steps, arc) = (w.points.len() - 1, w.arc[w.arc.len() - 1]);
        if steps - crawl.0 == CRAWL_WINDOW {
            if arc - crawl.1 < CRAWL_WINDOW as f64 * CRAWL_FRACTION * options.step {
                w.end = Some(failure(arm, &q));
                return Ok(w);
            }
            crawl = (steps, arc);
        }
    }
    Ok(w)
}

/// Why a walk that cannot go on ends at q.
fn failure<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> CurveEnd {
    if minors::kinematic_ratio(&arm.jacobian(q)) < 10.0 * KINEMATIC_GATE {
        CurveEnd::KinematicSingularity
    } else {
        CurveEnd::Stalled
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nullspace_runtime::JointKind;

    /// A walk of `laps` turns round the circle of radius 0.5 about (1, 1) in θ2–θ3, 0.05 of
    /// arc a step, its points indexed as the walk indexes them.
    fn circle(laps: f64) -> (Walk<3>, Visited<3>) {
        let torus = Torus::new(&[JointKind::Revolute; 3]);
        let at = |s: f64| {
            let a = s / 0.5;
            (
                SVector::<f64, 3>::new(0.0, 1.0 + 0.5 * a.cos(), 1.0 + 0.5 * a.sin()),
                SVector::<f64, 3>::new(0.0, -a.sin(), a.cos()),
            )
        };
        let steps = (laps * std::f64::consts::TAU * 0.5 / 0.05) as usize;
        let mut w = Walk {
            points: vec![],
            tangents: vec![],
            arc: vec![],
            end: None,
        };
        let mut visited = Visited {
            torus,
            step: 0.05,
            cells: HashMap::new(),
        };
        for k in 0..=steps {
            let (p, t) = at(0.05 * k as f64);
            visited.insert(k, &p);
            w.points.push(p);
            w.tangents.push(t);
            w.arc.push(0.05 * k as f64);
        }
        (w, visited)
    }

    /// Whether the point of arc s of the circle, `off` outside it, going the way `dir`
    /// says, lies on a stretch of `w` 0.2 or more of arc back.
    fn passed(w: &Walk<3>, visited: &Visited<3>, s: f64, dir: f64, off: f64) -> bool {
        let a = s / 0.5;
        let r = 0.5 + off;
        let p = SVector::<f64, 3>::new(0.0, 1.0 + r * a.cos(), 1.0 + r * a.sin());
        let t = SVector::<f64, 3>::new(0.0, -a.sin(), a.cos()) * dir;
        visited.passed(w, &p, &t, 0.2)
    }

    #[test]
    fn a_walk_that_comes_round_again_is_caught_where_it_passed() {
        let (w, visited) = circle(1.5);
        // between two points of the first lap, the way it went: caught, wherever the
        // cells' edges fall
        for k in 0..40 {
            assert!(passed(&w, &visited, 0.3 + 0.0123 * f64::from(k), 1.0, 0.0));
        }
        // the other way, or a branch 0.01 beside it: not the same stretch
        assert!(!passed(&w, &visited, 1.0125, -1.0, 0.0));
        assert!(!passed(&w, &visited, 1.0125, 1.0, 0.01));
        // wrapped by 2π in θ3 it is the same place on the torus
        let p = (w.points[20] + w.points[21]) * 0.5;
        let shifted = p + SVector::<f64, 3>::new(0.0, 0.0, std::f64::consts::TAU);
        assert!(visited.passed(&w, &shifted, &w.tangents[20], 0.2));
    }

    #[test]
    fn the_stretch_just_walked_is_no_return() {
        let (w, visited) = circle(0.9);
        let end = w.arc[w.arc.len() - 1];
        assert!(!passed(&w, &visited, end - 0.1, 1.0, 0.0));
        // but 0.2 of arc back it is
        assert!(passed(&w, &visited, end - 0.3, 1.0, 0.0));
    }
}
