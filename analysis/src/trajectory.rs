//! Task trajectories x_d(t): the paper's circle (Eq. 18), straight lines, closures.

use nalgebra::SVector;

/// A desired task trajectory x_d(t) on [0, `duration`].
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, Trajectory};
/// let c = Circle { r: 1.0, c: 3.0 };
/// let (x0, v0) = (c.position(0.0), c.velocity(0.0));
/// assert!((x0 - nullspace_runtime::SVector::from([2.0, 0.0])).norm() < 1e-12);
/// assert!(v0.norm() > 0.0);
/// ```
pub trait Trajectory<const M: usize> {
    /// x_d(t).
    fn position(&self, t: f64) -> SVector<f64, M>;
    /// ẋ_d(t).
    fn velocity(&self, t: f64) -> SVector<f64, M>;
    /// The end time.
    fn duration(&self) -> f64;
}

/// Eq. 18: x(t) = (−r cos 2πt + c, −r sin 2πt), one counter-clockwise turn in unit time,
/// from (c − r, 0) through (c + r, 0) at t = 1/2.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, Trajectory};
/// let c = Circle { r: 1.0, c: 3.0 };
/// assert!((c.position(0.5)[0] - 4.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Circle {
    /// Radius r.
    pub r: f64,
    /// x1-position c of the centre.
    pub c: f64,
}

impl Trajectory<2> for Circle {
    fn position(&self, t: f64) -> SVector<f64, 2> {
        let (s, co) = (std::f64::consts::TAU * t).sin_cos();
        SVector::from([-self.r * co + self.c, -self.r * s])
    }
    fn velocity(&self, t: f64) -> SVector<f64, 2> {
        let w = std::f64::consts::TAU;
        let (s, co) = (w * t).sin_cos();
        SVector::from([self.r * w * s, -self.r * w * co])
    }
    fn duration(&self) -> f64 {
        1.0
    }
}

/// A straight line from `from` to `to` at constant speed over `duration`.
///
/// # Example
/// ```
/// use nullspace_runtime::SVector;
/// use nullspace_analysis::{Line, Trajectory};
/// let l = Line { from: SVector::from([2.0, 0.0]), to: SVector::from([4.0, 0.0]), duration: 2.0 };
/// assert_eq!(l.position(1.0), SVector::from([3.0, 0.0])); // halfway at half the time
/// assert_eq!(l.velocity(0.3), SVector::from([1.0, 0.0]));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<const M: usize> {
    /// Start.
    pub from: SVector<f64, M>,
    /// End.
    pub to: SVector<f64, M>,
    /// Time to travel it.
    pub duration: f64,
}

impl<const M: usize> Trajectory<M> for Line<M> {
    fn position(&self, t: f64) -> SVector<f64, M> {
        self.from + (self.to - self.from) * (t / self.duration)
    }
    fn velocity(&self, _t: f64) -> SVector<f64, M> {
        (self.to - self.from) / self.duration
    }
    fn duration(&self) -> f64 {
        self.duration
    }
}

/// Any closure x_d(t); the velocity comes from a central difference (step 1e-6·duration).
///
/// # Example
/// ```
/// use nullspace_runtime::SVector;
/// use nullspace_analysis::{FnTrajectory, Trajectory};
/// let t = FnTrajectory { f: |s: f64| SVector::from([2.0 + s * s, 0.0]), duration: 1.0 };
/// // the velocity by central differences: d(s²)/ds = 2s
/// assert!((t.velocity(0.5) - SVector::from([1.0, 0.0])).norm() < 1e-8);
/// ```
pub struct FnTrajectory<F> {
    /// x_d(t).
    pub f: F,
    /// The end time.
    pub duration: f64,
}

impl<const M: usize, F: Fn(f64) -> SVector<f64, M>> Trajectory<M> for FnTrajectory<F> {
    fn position(&self, t: f64) -> SVector<f64, M> {
        (self.f)(t)
    }
    fn velocity(&self, t: f64) -> SVector<f64, M> {
        let h = 1e-6 * self.duration.max(1e-300);
        ((self.f)(t + h) - (self.f)(t - h)) / (2.0 * h)
    }
    fn duration(&self) -> f64 {
        self.duration
    }
}
