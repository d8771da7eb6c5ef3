//! The Krawczyk test on one box of a square system, and the small interval linear
//! algebra it needs.
//!
//! With m the midpoint of X, C ≈ F′(m)⁻¹ and F′(X) an enclosure of the Jacobian over X,
//! K(X) = m − C F(m) + (I − C F′(X))(X − m) holds every zero of F in X. K(X) ⊂ int X
//! proves exactly one zero in X (and F′ regular on X); K(X) ∩ X = ∅ proves none
//! (Krawczyk 1969, Moore 1977; Neumaier, *Interval methods for systems of equations*, 5.1).

use nalgebra::DMatrix;
use nullspace_runtime::{Interval, Taylor, Taylor2};

/// A square system over boxes, with a choice the system makes per box (a pivot).
pub(crate) trait BoxSystem: Sync {
    /// What the system fixes per box so that F is one function over it.
    type Choice: Copy + Send + Sync + core::fmt::Debug + PartialEq;
    /// The number of unknowns (and equations).
    fn dim(&self) -> usize;
    /// Which coordinates are angles (2π-periodic).
    fn periodic(&self) -> &[bool];
    /// The enclosures without derivatives, before the Krawczyk test: whether they prove
    /// `x` empty (what decides a box where no choice exists), and if not, where to split
    /// and whether the test is worth its cost there.
    fn screen(&self, x: &[Interval]) -> Screen;
    /// Whether `x` lies wholly in a band the system leaves out on purpose (near a
    /// kinematic singularity, where its solutions are not isolated): such boxes are
    /// neither searched nor counted as undecided, and the certificate says so.
    fn band(&self, _x: &[Interval]) -> bool {
        false
    }
    /// F(x) and F′(x), enclosed over the box `x` (a point box for a point), with `choice`
    /// or, if `None`, the one the box's own enclosure makes (a pivot whose minor excludes
    /// 0 there); `None` if there is none.
    fn eval(&self, x: &[Interval], choice: Option<Self::Choice>) -> Option<(Eval, Self::Choice)>;
}

/// What [`BoxSystem::screen`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Screen {
    /// Some F_i(X) excludes 0: no zero in the box.
    Empty,
    /// Nothing proven.
    Open {
        /// Whether every row of F is nearly linear over the box: its Taylor remainder at
        /// most [`LINEAR`] of its linear part's range. Where it is not, F′ varies over the
        /// box as much as F′ is, and K(X) cannot fall inside X: the test is skipped and
        /// split along `axis`, which changes what is proven nowhere, only how soon.
        linear: bool,
        /// The coordinate along which the rows vary most over the box, by their models'
        /// linear parts (each row's smear Σ_k |g_k| normalised to 1, summed over rows:
        /// Kearfott's smear), or `None` without models.
        axis: Option<usize>,
    },
}

/// The remainder's share of the linear part's range below which a row counts as
/// nearly linear over a box ([`Screen::Open`]).
pub(crate) const LINEAR: f64 = 0.25;

/// The screen of rows of F as first-order Taylor models in θ1…θn over a box of
/// θ2…θn (θ1 fixed): empty if a row's bound excludes 0 or the linearisation has no
/// zero in the box ([`linearly_empty`]), else whether every row is nearly linear.
pub(crate) fn judge<const N: usize>(rows: &[Taylor<N>]) -> Screen {
    if rows.iter().any(|r| !r.bound().contains_zero()) || linearly_empty(rows) {
        return Screen::Empty;
    }
    let (mut linear, mut score) = (true, [0.0; N]);
    for r in rows {
        let slopes = r.g.iter().fold(0.0, |s, g| s + g.mag());
        linear &= r.c.width() <= LINEAR * slopes;
        if slopes.is_finite() && slopes > 0.0 {
            for (s, g) in score.iter_mut().zip(&r.g) {
                *s += g.mag() / slopes;
            }
        }
    }
    let axis = (0..N)
        .filter(|&k| score[k] > 0.0)
        .max_by(|&a, &b| score[a].total_cmp(&score[b]));
    Screen::Open { linear, axis }
}

/// [`judge`] of second-order models: each row's own bound first (tighter than its
/// first-order part's), then the first-order parts together.
pub(crate) fn judge2<const N: usize>(rows: &[Taylor2<N>]) -> Screen {
    if rows.iter().any(|r| !r.bound().contains_zero()) {
        return Screen::Empty;
    }
    judge(&rows.iter().map(Taylor2::linearised).collect::<Vec<_>>())
}

/// Whether 0 ∈ C + G t has no solution t ∈ [−1, 1]^d, where F(θ) ∈ C + G t(θ) over the
/// box (the rows' Taylor models; θ_{k+2} is slot k, the last slot unused): one sweep of
/// interval Gauss–Seidel on P C + (P G) t, P the inverse of G's midpoint. Each row
/// alone may hold 0 while the rows together cannot vanish: the models' linear parts are
/// exact to first order, so the preconditioned system sees how the rows move together
/// (Neumaier 1990, 4.3, on a linear enclosure instead of the mean-value form).
fn linearly_empty<const N: usize>(rows: &[Taylor<N>]) -> bool {
    let d = rows.len();
    if d + 1 != N {
        return false;
    }
    let a = DMatrix::from_fn(d, d, |i, j| rows[i].g[j].mid());
    if a.iter().any(|v| !v.is_finite()) {
        return false;
    }
    let Some(p) = a.try_inverse() else {
        return false;
    };
    let zero = Interval::point(0.0);
    let pc: Vec<Interval> = (0..d)
        .map(|i| (0..d).fold(zero, |s, l| s + Interval::point(p[(i, l)]) * rows[l].c))
        .collect();
    let pg = |i: usize, j: usize| {
        (0..d).fold(zero, |s, l| s + Interval::point(p[(i, l)]) * rows[l].g[j])
    };
    let mut t = vec![Interval::new(-1.0, 1.0); d];
    for i in 0..d {
        let rest = (0..d)
            .filter(|&j| j != i)
            .fold(pc[i], |s, j| s + pg(i, j) * t[j]);
        let diag = pg(i, i);
        if diag.contains_zero() {
            if !rest.contains_zero() && diag == zero {
                return true;
            }
            continue;
        }
        match (-rest / diag).intersect(t[i]) {
            Some(v) => t[i] = v,
            None => return true,
        }
    }
    false
}

/// F and F′ over a box.
#[derive(Clone, Debug)]
pub(crate) struct Eval {
    /// F (d).
    pub f: Vec<Interval>,
    /// F′ (d × d), row-major.
    pub jac: Vec<Interval>,
}

/// What the test proved about a box.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// No zero in the box.
    Empty,
    /// Exactly one zero, inside the returned box (K(X) ∩ X, within X).
    Unique(Vec<Interval>),
    /// Every zero of the box lies in the returned, smaller box (K(X) ∩ X).
    Contracted(Vec<Interval>),
    /// Nothing proven.
    Unknown,
}

pub(crate) fn mids(x: &[Interval]) -> Vec<f64> {
    x.iter().map(|v| v.mid()).collect()
}

/// The midpoints' inverse, if the midpoint matrix is invertible.
fn preconditioner(jac: &[Interval], d: usize) -> Option<DMatrix<f64>> {
    let m = DMatrix::from_row_iterator(d, d, jac.iter().map(|v| v.mid()));
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    m.try_inverse()
}

/// A point matrix times an interval vector.
fn apply(c: &DMatrix<f64>, v: &[Interval]) -> Vec<Interval> {
    (0..c.nrows())
        .map(|i| {
            v.iter()
                .enumerate()
                .fold(Interval::point(0.0), |acc, (j, &x)| {
                    acc + Interval::point(c[(i, j)]) * x
                })
        })
        .collect()
}

/// The Krawczyk test on `x` with the box's own choice (or `choice`), and the axis to
/// split if it decides nothing: `None` if there is no choice for the box.
pub(crate) fn krawczyk<S: BoxSystem>(
    sys: &S,
    x: &[Interval],
    choice: Option<S::Choice>,
) -> Option<(Verdict, S::Choice, usize)> {
    let (over, choice) = sys.eval(x, choice)?;
    let axis = smear_axis(&over.jac, x);
    Some((test(sys, x, over, choice), choice, axis))
}

/// The axis along which F varies most over `x`: the largest Σ_i |F′_ij| w_j / s_i, each
/// row scaled by its own total s_i = Σ_j |F′_ij| w_j so that the constraint and the
/// gradient rows count alike (Kearfott's smear, row-normalised). Splitting there shrinks
/// the enclosures fastest; the widest axis (the fallback where F′ is unbounded) ignores
/// how F depends on it.
fn smear_axis(jac: &[Interval], x: &[Interval]) -> usize {
    let d = x.len();
    let mut score = vec![0.0; d];
    for i in 0..d {
        let row: Vec<f64> = (0..d)
            .map(|j| jac[i * d + j].mag() * x[j].width())
            .collect();
        let total: f64 = row.iter().sum();
        if total.is_finite() && total > 0.0 {
            for j in 0..d {
                score[j] += row[j] / total;
            }
        }
    }
    if score.iter().all(|s| *s == 0.0) {
        return super::prune::widest(x);
    }
    (0..d)
        .max_by(|&a, &b| score[a].total_cmp(&score[b]))
        .unwrap_or(0)
}

fn test<S: BoxSystem>(sys: &S, x: &[Interval], over: Eval, choice: S::Choice) -> Verdict {
    let d = sys.dim();
    if over.f.iter().any(|f| !f.contains_zero()) {
        return Verdict::Empty;
    }
    let m = mids(x);
    let at: Vec<Interval> = m.iter().map(|&v| Interval::point(v)).collect();
    let Some((point, _)) = sys.eval(&at, Some(choice)) else {
        return Verdict::Unknown;
    };
    let dx: Vec<Interval> = x
        .iter()
        .zip(&m)
        .map(|(&xi, &mi)| xi - Interval::point(mi))
        .collect();
    // the mean-value form F(m) + F′(X)(X − m) encloses F over X, often far tighter
    for i in 0..d {
        let mv = (0..d).fold(point.f[i], |acc, j| acc + over.jac[i * d + j] * dx[j]);
        if !mv.contains_zero() {
            return Verdict::Empty;
        }
    }
    let Some(c) = preconditioner(&point.jac, d) else {
        return Verdict::Unknown;
    };
    let cf = apply(&c, &point.f);
    // I − C F′(X), row by row, times (X − m)
    let mut k = Vec::with_capacity(d);
    for i in 0..d {
        let mut acc = Interval::point(m[i]) - cf[i];
        for (j, &dxj) in dx.iter().enumerate() {
            let cj = (0..d).fold(Interval::point(0.0), |s, l| {
                s + Interval::point(c[(i, l)]) * over.jac[l * d + j]
            });
            let e = Interval::point(if i == j { 1.0 } else { 0.0 }) - cj;
            acc = acc + e * dxj;
        }
        k.push(acc);
    }
    if k.iter().zip(x).all(|(ki, xi)| ki.interior_of(*xi)) {
        return Verdict::Unique(k);
    }
    let mut cut = Vec::with_capacity(d);
    for (ki, xi) in k.iter().zip(x) {
        match ki.intersect(*xi) {
            Some(v) => cut.push(v),
            None => return Verdict::Empty,
        }
    }
    if cut.iter().zip(x).any(|(c, x)| c.width() < 0.9 * x.width()) {
        Verdict::Contracted(cut)
    } else {
        Verdict::Unknown
    }
}

/// Newton from the midpoint of `x` with the box's choice (midpoint enclosures as
/// values): an approximate zero, if the iteration settles within `steps`.
pub(crate) fn newton<S: BoxSystem>(sys: &S, x: &[Interval], choice: S::Choice) -> Option<Vec<f64>> {
    let d = sys.dim();
    let mut p = mids(x);
    for _ in 0..12 {
        let at: Vec<Interval> = p.iter().map(|&v| Interval::point(v)).collect();
        let (e, _) = sys.eval(&at, Some(choice))?;
        let c = preconditioner(&e.jac, d)?;
        let f: Vec<f64> = e.f.iter().map(|v| v.mid()).collect();
        let step = &c * nalgebra::DVector::from_vec(f);
        for (pi, si) in p.iter_mut().zip(step.iter()) {
            *pi -= si;
        }
        if !p.iter().all(|v| v.is_finite()) {
            return None;
        }
        let scale = p.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        if step.amax() <= 1e-14 * scale {
            return Some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// c + g₀ t₀ + g₁ t₁ (the third slot unused, as θ1's is).
    fn row(c: f64, g0: f64, g1: f64) -> Taylor<3> {
        let p = Interval::point;
        Taylor {
            c: p(c),
            g: [p(g0), p(g1), p(0.0)],
        }
    }

    #[test]
    fn rows_that_each_hold_zero_but_not_together_are_empty() {
        // 1.5 + t₀ ± t₁: each ranges over [−0.5, 3.5], together they vanish only at
        // t₀ = −1.5, outside the box
        let apart = [row(1.5, 1.0, 1.0), row(1.5, 1.0, -1.0)];
        assert!(apart.iter().all(|r| r.bound().contains_zero()));
        assert!(linearly_empty(&apart));
        assert_eq!(judge(&apart), Screen::Empty);
        // at t₀ = −0.5 they vanish inside it
        let inside = [row(0.5, 1.0, 1.0), row(0.5, 1.0, -1.0)];
        assert!(!linearly_empty(&inside));
        assert!(matches!(judge(&inside), Screen::Open { linear: true, .. }));
        // a remainder wider than the slopes' quarter: not nearly linear
        let mut curved = inside;
        curved[0].c = Interval::new(0.0, 1.0);
        assert!(matches!(judge(&curved), Screen::Open { linear: false, .. }));
    }
}
