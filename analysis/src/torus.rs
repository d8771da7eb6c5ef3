//! The configuration space of an arm: revolute coordinates are angles modulo 2π, prismatic
//! ones lengths on the line. Wrapping, distances, "already found" and quasi-random points
//! are written here once, so every search and trace agrees on when two configurations
//! are the same.

use nalgebra::SVector;
use nullspace_runtime::{JointKind, PlanarArm};

/// The first primes, one Halton base per joint (up to [`MAX_JOINTS`](nullspace_runtime::MAX_JOINTS)).
const PRIMES: [u32; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

// (in the runtime, where the URDF reader takes its angles to (−π, π] too)
pub use nullspace_runtime::wrap;

/// θ with its revolute coordinates wrapped to (−π, π] (prismatic ones as they are).
///
/// # Example
/// ```
/// use nullspace_runtime::JointKind::{Prismatic, Revolute};
/// use nullspace_analysis::wrapped;
/// let w = wrapped(&[7.0, -4.0, 0.5].into(), &[Revolute, Prismatic, Revolute]);
/// assert_eq!((w[1], w[2]), (-4.0, 0.5));
/// assert!((w[0] - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
/// ```
pub fn wrapped<const N: usize>(q: &SVector<f64, N>, kinds: &[JointKind; N]) -> Vec<f64> {
    Torus::new(kinds).wrap(q).iter().copied().collect()
}

/// Coordinate `dim` of the k-th point of the Halton sequence, in [0, 1): the radical
/// inverse of k in the dim-th prime base (the bases repeat after 16 dimensions).
///
/// # Example
/// ```
/// assert_eq!(nullspace_analysis::halton(3, 0), 0.75); // 3 = 11₂ → 0.11₂
/// ```
pub fn halton(k: u32, dim: usize) -> f64 {
    radical_inverse(k, PRIMES[dim % PRIMES.len()])
}

/// The k-th element of the van der Corput sequence in base b, in [0, 1).
fn radical_inverse(mut k: u32, b: u32) -> f64 {
    let (mut inv, mut f) = (0.0, 1.0 / f64::from(b));
    while k > 0 {
        inv += f64::from(k % b) * f;
        k /= b;
        f /= f64::from(b);
    }
    inv
}

/// Which coordinates of an n-joint arm are angles (a torus factor) and which are lengths.
///
/// # Example
/// ```
/// use nullspace_analysis::Torus;
/// use nullspace_runtime::{DhArm, SVector};
/// let torus = Torus::of_arm(&DhArm::paper());
/// let (a, b) = (SVector::from([3.1, 0.0, 0.0]), SVector::from([-3.1, 0.0, 0.0]));
/// // 3.1 and −3.1 are 2π − 6.2 ≈ 0.083 apart on the circle
/// assert!((torus.distance(&a, &b) - (std::f64::consts::TAU - 6.2)).abs() < 1e-12);
/// assert!(torus.contains([&a], &b, 0.1));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Torus<const N: usize> {
    revolute: [bool; N],
}

impl<const N: usize> Torus<N> {
    /// The space of joints of these kinds.
    pub fn new(kinds: &[JointKind; N]) -> Self {
        Self {
            revolute: kinds.map(|k| k == JointKind::Revolute),
        }
    }

    /// The space of `arm`'s joints.
    pub fn of_arm<const M: usize, const R: usize>(arm: &impl PlanarArm<N, M, R>) -> Self {
        Self::new(&arm.joint_kinds())
    }

    /// Whether joint `i` is revolute (its coordinate an angle).
    pub fn is_revolute(&self, i: usize) -> bool {
        self.revolute[i]
    }

    /// Revolute coordinates wrapped to (−π, π], prismatic ones as they are.
    pub fn wrap(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| if self.revolute[i] { wrap(q[i]) } else { q[i] })
    }

    /// a − b, its revolute coordinates the shortest way round.
    pub fn difference(&self, a: &SVector<f64, N>, b: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| {
            let d = a[i] - b[i];
            if self.revolute[i] { wrap(d) } else { d }
        })
    }

    /// The Euclidean length of [`difference`](Self::difference).
    pub fn distance(&self, a: &SVector<f64, N>, b: &SVector<f64, N>) -> f64 {
        self.difference(a, b)
            .iter()
            .map(|d| d * d)
            .sum::<f64>()
            .sqrt()
    }

    /// Whether one of `points` lies within `tol` of `q`: the one rule for "found already".
    pub fn contains<'a>(
        &self,
        points: impl IntoIterator<Item = &'a SVector<f64, N>>,
        q: &SVector<f64, N>,
        tol: f64,
    ) -> bool {
        points.into_iter().any(|p| self.distance(p, q) < tol)
    }

    /// The k-th point of a Halton sequence (k ≥ 1): revolute coordinates over (−π, π],
    /// prismatic ones over [−`span`, `span`]; the first `fixed` coordinates are 0 and the
    /// sequence's dimensions start after them (a quotient by the base rotation fixes one).
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::Torus;
    /// use nullspace_runtime::JointKind::{Prismatic, Revolute};
    /// let torus = Torus::new(&[Revolute, Prismatic, Revolute]);
    /// let p = torus.halton(1, 1, 2.0);
    /// // coordinate 1 is base 2's first point (1/2), coordinate 2 base 3's (1/3)
    /// assert_eq!(p[0], 0.0);
    /// assert_eq!(p[1], 0.0);
    /// assert!((p[2] - std::f64::consts::PI * (2.0 / 3.0 - 1.0)).abs() < 1e-15);
    /// ```
    pub fn halton(&self, k: u32, fixed: usize, span: f64) -> SVector<f64, N> {
        SVector::from_fn(|i, _| {
            if i < fixed {
                return 0.0;
            }
            let u = halton(k, i - fixed);
            if self.revolute[i] {
                std::f64::consts::PI * (2.0 * u - 1.0)
            } else {
                span * (2.0 * u - 1.0)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_is_the_radical_inverse() {
        assert_eq!(halton(1, 0), 0.5);
        assert_eq!(halton(3, 0), 0.75);
        assert!((halton(5, 1) - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }

    #[test]
    fn prismatic_coordinates_are_not_wrapped() {
        let t = Torus::new(&[JointKind::Prismatic, JointKind::Revolute]);
        let q = t.wrap(&SVector::from([7.0, 7.0]));
        assert_eq!(q[0], 7.0);
        assert!((q[1] - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
        let d = t.distance(
            &SVector::from([7.0, 7.0]),
            &SVector::from([0.0, 7.0 - std::f64::consts::TAU]),
        );
        assert!((d - 7.0).abs() < 1e-12);
    }
}
