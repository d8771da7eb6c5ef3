//! Small dense matrices of expression ids: determinants, minors and adjugates of 1×1 to
//! 3×3 blocks, column subsets, and symmetric assembly.

use crate::sym::{Graph, Id};

/// det of the square matrix `a` (size 1..=3) of ids, by cofactors along its last row.
pub(crate) fn det(g: &mut Graph, a: &[Vec<Id>]) -> Id {
    match a.len() {
        1 => a[0][0],
        2 => {
            let p = g.mul(a[0][0], a[1][1]);
            let q = g.mul(a[0][1], a[1][0]);
            g.sub(p, q)
        }
        3 => {
            // Along the last row, so 2×2 minors of the first two (position) rows are shared.
            let mut terms = Vec::new();
            for c in 0..3 {
                let cols: Vec<usize> = (0..3).filter(|&k| k != c).collect();
                let sub: Vec<Vec<Id>> = (0..2)
                    .map(|r| cols.iter().map(|&k| a[r][k]).collect())
                    .collect();
                let minor = det(g, &sub);
                let t = g.mul(a[2][c], minor);
                terms.push(if c == 1 { g.neg(t) } else { t });
            }
            g.sum(terms)
        }
        _ => unreachable!("m is 2 or 3"),
    }
}

/// det J[:, cols].
pub(crate) fn minor(g: &mut Graph, j: &[Vec<Id>], cols: &[usize]) -> Id {
    let sub: Vec<Vec<Id>> = j
        .iter()
        .map(|row| cols.iter().map(|&c| row[c]).collect())
        .collect();
    det(g, &sub)
}

/// Σ of the squared k×k minors of the k rows `rows` over every choice of k columns: by
/// Cauchy–Binet, det(A Aᵀ) as a sum of squares, which keeps its relative accuracy as it
/// goes to 0.
pub(crate) fn squared_minors(g: &mut Graph, rows: &[Vec<Id>]) -> Id {
    let terms: Vec<Id> = subsets(rows[0].len(), rows.len())
        .iter()
        .map(|cols| {
            let d = minor(g, rows, cols);
            g.powi(d, 2)
        })
        .collect();
    g.sum(terms)
}

/// The adjugate (transposed cofactors) of a 2×2 or 3×3 matrix of ids.
pub(crate) fn adjugate_matrix(g: &mut Graph, a: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let k = a.len();
    (0..k)
        .map(|i| {
            (0..k)
                .map(|j| {
                    // cofactor (j, i)
                    let sub: Vec<Vec<Id>> = (0..k)
                        .filter(|&r| r != j)
                        .map(|r| (0..k).filter(|&c| c != i).map(|c| a[r][c]).collect())
                        .collect();
                    let d = det(g, &sub);
                    if (i + j).is_multiple_of(2) {
                        d
                    } else {
                        g.neg(d)
                    }
                })
                .collect()
        })
        .collect()
}

/// All increasing k-subsets of 0..n, in lexicographic order.
pub(crate) fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![vec![]];
    }
    let mut out = Vec::new();
    for first in 0..n {
        for rest in subsets(n, k - 1) {
            if rest.first().is_none_or(|&r| r > first) {
                out.push([vec![first], rest].concat());
            }
        }
    }
    out
}

/// An n×n symmetric matrix from its upper triangle, `entry(k, l)` for k ≤ l.
pub(crate) fn symmetric(n: usize, mut entry: impl FnMut(usize, usize) -> Id) -> Vec<Vec<Id>> {
    let mut out = vec![vec![Id(0); n]; n];
    for k in 0..n {
        for l in k..n {
            let e = entry(k, l);
            out[k][l] = e;
            out[l][k] = e;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_lexicographic() {
        assert_eq!(
            subsets(4, 2),
            vec![
                vec![0, 1],
                vec![0, 2],
                vec![0, 3],
                vec![1, 2],
                vec![1, 3],
                vec![2, 3]
            ]
        );
        assert_eq!(subsets(5, 3).len(), 10);
    }
}
