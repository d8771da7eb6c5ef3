//! The Morse index proven: how many eigenvalues of every symmetric matrix in an
//! interval matrix are negative, or `None` if the enclosure cannot tell.
//!
//! With V the eigenvectors of the midpoint matrix, every S in A has VᵀSV in the
//! enclosure Ã = VᵀAV. Gershgorin's discs of Ã (centre Ã_ii, radius Σ_{j≠i} |Ã_ij|)
//! hold the eigenvalues, and a union of k discs apart from the others holds exactly k
//! of them; so if every disc lies left or right of 0, VᵀSV has as many negative
//! eigenvalues as there are discs on the left. Then VᵀSV is regular, so V is too, and by
//! Sylvester's law of inertia S has the same count.

use nalgebra::DMatrix;
use nullspace_runtime::Interval;

/// The number of negative eigenvalues, proven for every symmetric matrix in `a`.
pub(crate) fn proven_index(a: &DMatrix<Interval>) -> Option<usize> {
    let r = a.nrows();
    let mid = DMatrix::from_fn(r, r, |i, j| 0.5 * (a[(i, j)].mid() + a[(j, i)].mid()));
    if mid.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let v = mid.symmetric_eigen().eigenvectors;
    let zero = Interval::point(0.0);
    let vt_a_v = |i: usize, j: usize| {
        let mut s = zero;
        for k in 0..r {
            for l in 0..r {
                s = s + Interval::point(v[(k, i)]) * a[(k, l)] * Interval::point(v[(l, j)]);
            }
        }
        s
    };
    let t = DMatrix::from_fn(r, r, vt_a_v);
    let mut negative = 0;
    for i in 0..r {
        let radius = (0..r)
            .filter(|&j| j != i)
            .fold(zero, |s, j| s + Interval::point(t[(i, j)].mag()));
        let (lo, hi) = (t[(i, i)] - radius, t[(i, i)] + radius);
        if hi.hi < 0.0 {
            negative += 1;
        } else if lo.lo <= 0.0 {
            return None;
        }
    }
    Some(negative)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(m: &[f64], r: usize) -> DMatrix<Interval> {
        DMatrix::from_row_iterator(r, r, m.iter().map(|&v| Interval::point(v)))
    }

    #[test]
    fn indices_of_definite_and_indefinite_matrices() {
        assert_eq!(proven_index(&point(&[-2.0, 1.0, 1.0, -3.0], 2)), Some(2));
        assert_eq!(proven_index(&point(&[2.0, 1.0, 1.0, 3.0], 2)), Some(0));
        assert_eq!(proven_index(&point(&[1.0, 2.0, 2.0, 1.0], 2)), Some(1)); // eigenvalues 3, −1
        // singular, or an enclosure that holds matrices of either sign: unproven
        assert_eq!(proven_index(&point(&[1.0, 1.0, 1.0, 1.0], 2)), None);
        let wide = DMatrix::from_element(1, 1, Interval::new(-1.0, 2.0));
        assert_eq!(proven_index(&wide), None);
        let narrow = DMatrix::from_element(1, 1, Interval::new(-2.0, -1.0));
        assert_eq!(proven_index(&narrow), Some(1));
    }
}
