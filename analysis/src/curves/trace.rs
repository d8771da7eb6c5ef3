//! A traced algorithmic curve and its report: what hangs on the curve alone (length,
//! extremes found on the curve itself, kinematic singularities passed, samples from a
//! canonical start), not on where the trace began or the steps it took.

use nalgebra::SVector;

use super::walk::{correct, handle, null_vector, walk};
use super::{AlgorithmicCurve, CurveEnd, CurveOptions};
use crate::quotient::{AlgorithmicPoint, CURVE_SPACING, KINEMATIC_GATE};
use crate::{AnalysisError, Torus, quotient};
use nullspace_runtime::{JointKind, PlanarArm, minors};

/// A traced curve: points on it (θ1 = 0, unwrapped along the curve), the unit tangent at
/// each and the arc length to each.
#[derive(Clone, Debug)]
pub(super) struct Trace<const N: usize> {
    points: Vec<SVector<f64, N>>,
    tangents: Vec<SVector<f64, N>>,
    arc: Vec<f64>,
    /// `None` when closed, else why each end ends (start, finish).
    ends: Option<[CurveEnd; 2]>,
}

impl<const N: usize> Trace<N> {
    /// The whole curve through q: one walk if it closes, else one each way, joined.
    ///
    /// # Errors
    /// [`AnalysisError::Interrupted`] on Ctrl-C or past the study's deadline.
    pub(super) fn through<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        arm: &A,
        q: &SVector<f64, N>,
        options: &CurveOptions,
    ) -> Result<Option<Self>, AnalysisError> {
        let Some(t0) = quotient::system(arm, q).and_then(|(_, jac)| null_vector(&jac, None)) else {
            return Ok(None);
        };
        let ahead = walk(arm, q, &t0, options, true)?;
        let Some(finish) = ahead.end else {
            return Ok(Some(Self {
                points: ahead.points,
                tangents: ahead.tangents,
                arc: ahead.arc,
                ends: None,
            })
            .filter(|t| t.points.len() >= 3));
        };
        let back = walk(arm, q, &-t0, options, false)?;
        let start = back.end.unwrap_or(CurveEnd::Stalled);
        let total = back.arc[back.arc.len() - 1];
        let mut trace = Self {
            points: back.points.iter().rev().copied().collect(),
            tangents: back.tangents.iter().rev().map(|t| -t).collect(),
            arc: back.arc.iter().rev().map(|a| total - a).collect(),
            ends: Some([start, finish]),
        };
        trace.points.extend(&ahead.points[1..]);
        trace.tangents.extend(&ahead.tangents[1..]);
        trace.arc.extend(ahead.arc[1..].iter().map(|a| a + total));
        // a point alone (both walks failed at once) is no curve
        Ok((trace.points.len() >= 2).then_some(trace))
    }

    fn length(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// The distance from q to the trace's chords, on the torus.
    pub(super) fn distance(&self, torus: &Torus<N>, q: &SVector<f64, N>) -> f64 {
        self.points
            .windows(2)
            .map(|w| {
                let s = torus.difference(q, &w[0]);
                let d = w[1] - w[0];
                let lambda = (s.dot(&d) / d.dot(&d)).clamp(0.0, 1.0);
                if lambda.is_finite() {
                    (s - d * lambda).norm()
                } else {
                    s.norm()
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The point at arc length a: Hermite interpolation on its step, then Newton onto the
    /// curve.
    fn at<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        a: f64,
    ) -> SVector<f64, N> {
        let i = self
            .arc
            .partition_point(|&s| s <= a)
            .clamp(1, self.arc.len() - 1)
            - 1;
        let (p, q) = (self.points[i], self.points[i + 1]);
        let span = self.arc[i + 1] - self.arc[i];
        let s = if span > 0.0 {
            ((a - self.arc[i]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (t, u) = (self.tangents[i], self.tangents[i + 1]);
        let c = handle(&p, &t, &q, &u);
        let guess = p * (2.0 * s.powi(3) - 3.0 * s * s + 1.0)
            + t * (c * (s.powi(3) - 2.0 * s * s + s))
            + q * (-2.0 * s.powi(3) + 3.0 * s * s)
            + u * (c * (s.powi(3) - s * s));
        // onto the curve in the hyperplane normal to the chord: a step's guess is close
        let normal = (q - p).normalize();
        correct(arm, &guess, &normal).map_or(guess, |(q, _, _)| q)
    }

    /// The report of the trace: what hangs on the curve alone, not on where the trace
    /// began or the steps it took.
    pub(super) fn curve<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
    ) -> AlgorithmicCurve {
        let radius = |q: &SVector<f64, N>| {
            let x = arm.position(q);
            x[0].hypot(x[1])
        };
        let wrist = |q: &SVector<f64, N>| crate::surface::reach_point(arm, q).norm();
        let radii: Vec<f64> = self.points.iter().map(radius).collect();
        let range = |values: &[f64], f: &dyn Fn(&SVector<f64, N>) -> f64| {
            [
                self.extremum(arm, values, f, 1.0).1,
                self.extremum(arm, values, f, -1.0).1,
            ]
        };
        let revolute_wrist = arm.joint_kinds()[N - 1] == JointKind::Revolute;
        let length = self.length();
        let (from, sign, mut ends) = match self.ends {
            None => {
                // from the least |x|, the way θ2 grows there; where mirror images share it
                // (a curve its own mirror image), from the one of greater sin θ
                let low = radii.iter().copied().fold(f64::INFINITY, f64::min);
                let last = radii.len() - 1;
                let mut best: Option<(f64, f64, Vec<f64>, usize)> = None;
                for i in 0..last {
                    let before = radii[if i == 0 { last - 1 } else { i - 1 }];
                    let local = radii[i] <= before && radii[i] <= radii[i + 1];
                    // a vertex can sit h²·|x|''/8 above the curve's minimum next to it
                    if !local || radii[i] > low + 1e-2 * (1.0 + low) {
                        continue;
                    }
                    let (a, v) = self.refine_extremum(arm, i, &radii, &radius, 1.0);
                    let key = sine_key(&self.at(arm, a.rem_euclid(length)));
                    let better = best.as_ref().is_none_or(|(_, bv, bk, _)| {
                        let tie = (v - bv).abs() <= 1e-9 * (1.0 + bv.abs());
                        if tie { key > *bk } else { v < *bv }
                    });
                    if better {
                        best = Some((a, v, key, i));
                    }
                }
                let (from, _, _, i) = best.unwrap_or((0.0, radii[0], Vec::new(), 0));
                let sign = if self.tangents[i][1] >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                (from, sign, Vec::new())
            }
            Some([a, b]) => {
                let (r0, r1) = (radii[0], radii[radii.len() - 1]);
                let tie = (r0 - r1).abs() <= 1e-9 * (1.0 + r0.abs());
                let reverse = if tie {
                    sine_key(&self.points[self.points.len() - 1]) > sine_key(&self.points[0])
                } else {
                    r1 < r0
                };
                if reverse {
                    (length, -1.0, vec![b, a])
                } else {
                    (0.0, 1.0, vec![a, b])
                }
            }
        };
        ends.shrink_to_fit();
        let count = (length / CURVE_SPACING).floor() as usize + usize::from(self.ends.is_some());
        let samples = (0..count.max(1))
            .map(|j| {
                let a = from + sign * j as f64 * CURVE_SPACING;
                let a = if self.ends.is_none() {
                    a.rem_euclid(length)
                } else {
                    a.clamp(0.0, length)
                };
                AlgorithmicPoint::at(arm, &self.at(arm, a))
            })
            .collect();
        AlgorithmicCurve {
            closed: self.ends.is_none(),
            ends,
            length,
            radius: range(&radii, &radius),
            singular_crossings: self.crossings(arm),
            wrist_radius: revolute_wrist.then(|| {
                let wrists: Vec<f64> = self.points.iter().map(wrist).collect();
                range(&wrists, &wrist)
            }),
            samples,
        }
    }
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&a, &b| v[a].total_cmp(&v[b]))
        .unwrap_or(0)
}

impl<const N: usize> Trace<N> {
    /// Where along the trace `f` (`values` at the points) is least (`sign` 1) or greatest
    /// (`sign` −1), and its value there: golden-section search on the curve itself, over
    /// the steps either side of the extreme point (across the start of a closed trace), so
    /// that it hangs on no step.
    fn extremum<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        values: &[f64],
        f: &dyn Fn(&SVector<f64, N>) -> f64,
        sign: f64,
    ) -> (f64, f64) {
        let signed: Vec<f64> = values.iter().map(|v| sign * v).collect();
        self.refine_extremum(arm, argmin(&signed), values, f, sign)
    }

    /// How often the trace passes through a kinematic singularity: the local minima of
    /// H/|J|^m at its points (its ends aside) that a search on the curve takes below ten
    /// times the gate, wherever the steps fell.
    fn crossings<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(&self, arm: &A) -> usize {
        let ratio = |q: &SVector<f64, N>| minors::kinematic_ratio(&arm.jacobian(q));
        let values: Vec<f64> = self.points.iter().map(ratio).collect();
        let last = values.len() - 1;
        let closed = self.ends.is_none();
        (0..last)
            .filter(|&i| {
                let before = match (i, closed) {
                    (0, true) => values[last - 1],
                    (0, false) => return false,
                    _ => values[i - 1],
                };
                values[i] <= before
                    && values[i] <= values[i + 1]
                    && (closed || i + 1 < last)
                    && values[i] < 0.05
                    && self.refine_extremum(arm, i, &values, &ratio, 1.0).1 < 10.0 * KINEMATIC_GATE
            })
            .count()
    }

    /// The extremum of `f` on the steps either side of point i, as [`Self::extremum`].
    fn refine_extremum<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        i: usize,
        values: &[f64],
        f: &dyn Fn(&SVector<f64, N>) -> f64,
        sign: f64,
    ) -> (f64, f64) {
        let last = values.len() - 1;
        let length = self.length();
        let (mut lo, mut hi) = if 0 < i && i < last {
            (self.arc[i - 1], self.arc[i + 1])
        } else if self.ends.is_none() && last >= 2 {
            (self.arc[last - 1] - length, self.arc[1])
        } else {
            return (self.arc[i], values[i]);
        };
        let at = |a: f64| {
            let a = if self.ends.is_none() {
                a.rem_euclid(length)
            } else {
                a
            };
            sign * f(&self.at(arm, a))
        };
        let mut best = (self.arc[i], sign * values[i]);
        let ratio = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        let (mut fa, mut fb) = (at(a), at(b));
        // a point of the curve to 1e-8 rad puts the value within O(1e-16) of its extremum
        while hi - lo > 1e-8 {
            if fa < fb {
                (hi, b, fb) = (b, a, fa);
                a = hi - ratio * (hi - lo);
                fa = at(a);
            } else {
                (lo, a, fa) = (a, b, fb);
                b = lo + ratio * (hi - lo);
                fb = at(b);
            }
            for (s, v) in [(a, fa), (b, fb)] {
                if v < best.1 {
                    best = (s, v);
                }
            }
        }
        (best.0, sign * best.1)
    }
}

/// sin θ2, …, sin θn to 1e-7: a key that mirror images (θ ↦ −θ) tell apart and that the
/// wrap at ±π does not change.
fn sine_key<const N: usize>(q: &SVector<f64, N>) -> Vec<f64> {
    q.iter().skip(1).map(|v| (v.sin() / 1e-7).round()).collect()
}
