//! The separate check every certificate passes before it is reported: each leaf of the
//! paving evaluated again from scratch and its claim tested again, with code written
//! apart from the search's (so that a slip in one is not repeated in the other).

use nullspace_runtime::Interval;

use super::krawczyk::{BoxSystem, Screen};
use super::prune::{Paving, inside_mod};

/// The Krawczyk image of `x`, written out plainly: m − C F(m) + (I − C F′(X))(X − m).
fn image<S: BoxSystem>(sys: &S, x: &[Interval], choice: S::Choice) -> Option<Vec<Interval>> {
    let d = sys.dim();
    let m: Vec<f64> = x.iter().map(|v| v.mid()).collect();
    let at: Vec<Interval> = m.iter().map(|&v| Interval::point(v)).collect();
    let (fm, _) = sys.eval(&at, Some(choice))?;
    let (fx, _) = sys.eval(x, Some(choice))?;
    let a = nalgebra::DMatrix::from_fn(d, d, |i, j| fm.jac[i * d + j].mid());
    let c = a.try_inverse()?;
    let ci = |i: usize, j: usize| Interval::point(c[(i, j)]);
    let mut k = Vec::with_capacity(d);
    for i in 0..d {
        let mut v = Interval::point(m[i]);
        for l in 0..d {
            v = v - ci(i, l) * fm.f[l];
        }
        for j in 0..d {
            let mut e = Interval::point(if i == j { 1.0 } else { 0.0 });
            for l in 0..d {
                e = e - ci(i, l) * fx.jac[l * d + j];
            }
            v = v + e * (x[j] - Interval::point(m[j]));
        }
        k.push(v);
    }
    Some(k)
}

/// Whether `x` is proven to hold no zero: some F_i(X) excludes 0, or K(X) misses X.
fn empty<S: BoxSystem>(sys: &S, x: &[Interval]) -> bool {
    if sys.screen(x) == Screen::Empty {
        return true;
    }
    let Some((fx, choice)) = sys.eval(x, None) else {
        return false;
    };
    if fx.f.iter().any(|f| f.lo > 0.0 || f.hi < 0.0) {
        return true;
    }
    // the mean-value form, then Krawczyk
    let d = sys.dim();
    let m: Vec<Interval> = x.iter().map(|v| Interval::point(v.mid())).collect();
    let Some((fm, _)) = sys.eval(&m, Some(choice)) else {
        return false;
    };
    for i in 0..d {
        let mut v = fm.f[i];
        for j in 0..d {
            v = v + fx.jac[i * d + j] * (x[j] - m[j]);
        }
        if v.lo > 0.0 || v.hi < 0.0 {
            return true;
        }
    }
    image(sys, x, choice).is_some_and(|k| k.iter().zip(x).any(|(k, x)| k.hi < x.lo || k.lo > x.hi))
}

/// Whether `x` is proven to hold exactly one zero: K(X) inside X's interior.
fn unique<S: BoxSystem>(sys: &S, x: &[Interval], choice: S::Choice) -> bool {
    image(sys, x, choice).is_some_and(|k| k.iter().zip(x).all(|(k, x)| x.lo < k.lo && k.hi < x.hi))
}

/// Every claim of `paving` over `domain`, tested again: proofs of uniqueness, tight boxes
/// inside their proofs, empty leaves, covered leaves inside a proof, and leaves that tile
/// the domain ([`tiles`]). The first failure, in words (the leaves are tested in
/// parallel, and the first in the paving's order is the one named); `Err` if the work was
/// interrupted.
pub(crate) fn verify<S: BoxSystem>(
    sys: &S,
    domain: &[Interval],
    paving: &Paving<S::Choice>,
) -> Result<Result<(), String>, crate::AnalysisError> {
    let empties =
        crate::interrupt::map(paving.excluded.len(), |i| empty(sys, &paving.excluded[i]))?;
    Ok(claims(sys, domain, paving, &empties))
}

/// [`verify`] with each excluded leaf's test done: `empties[i]` for `paving.excluded[i]`.
fn claims<S: BoxSystem>(
    sys: &S,
    domain: &[Interval],
    paving: &Paving<S::Choice>,
    empties: &[bool],
) -> Result<(), String> {
    let periodic = sys.periodic();
    for (k, z) in paving.zeros.iter().enumerate() {
        let proofs =
            core::iter::once((&z.proof, z.choice)).chain(z.also.iter().map(|(b, c)| (b, *c)));
        for (b, c) in proofs {
            if !unique(sys, b, c) {
                return Err(format!(
                    "zero {k}: its box does not pass the uniqueness test again"
                ));
            }
        }
        if !inside_mod(&z.tight, &z.proof, periodic) {
            return Err(format!("zero {k}: its tight box is not inside its proof"));
        }
    }
    for (x, &empty) in paving.excluded.iter().zip(empties) {
        if !empty {
            return Err(format!("a box proven empty does not pass again: {x:?}"));
        }
    }
    for x in &paving.covered {
        let inside = paving
            .zeros
            .iter()
            .any(|z| z.proofs().any(|p| inside_mod(x, p, periodic)));
        if !inside {
            return Err(format!("a covered box lies in no zero's proof: {x:?}"));
        }
    }
    for x in &paving.band {
        if !sys.band(x) {
            return Err(format!("a box in the excluded band is not in it: {x:?}"));
        }
    }
    let leaves: Vec<&[Interval]> = [
        &paving.excluded,
        &paving.covered,
        &paving.undecided,
        &paving.band,
    ]
    .into_iter()
    .flatten()
    .map(Vec::as_slice)
    .collect();
    tiles(domain, leaves)
}

/// Whether `leaves` are exactly the leaves of a bisection tree of `domain`, as the search
/// splits boxes: each node is one leaf, bound for bound, or its leaves all lie on one
/// side or the other of its midpoint along some axis, with leaves on both sides. So they
/// cover the domain and no two overlap; a lost, doubled or moved leaf fails.
fn tiles(domain: &[Interval], leaves: Vec<&[Interval]>) -> Result<(), String> {
    let same =
        |x: &[Interval], b: &[Interval]| x.iter().zip(b).all(|(x, b)| x.lo == b.lo && x.hi == b.hi);
    let mut stack = vec![(domain.to_vec(), leaves)];
    while let Some((b, s)) = stack.pop() {
        if let [x] = s[..]
            && same(x, &b)
        {
            continue;
        }
        let cut = (0..b.len()).find_map(|k| {
            let (lo, hi) = b[k].bisect();
            let (left, right): (Vec<&[Interval]>, Vec<&[Interval]>) =
                s.iter().partition(|x| x[k].hi <= lo.hi);
            let apart = right.iter().all(|x| x[k].lo >= hi.lo);
            (apart && !left.is_empty() && !right.is_empty()).then_some((k, lo, hi, left, right))
        });
        let Some((k, lo, hi, left, right)) = cut else {
            return Err(format!(
                "the leaves do not tile the domain: {} of them in {b:?}, which is neither one of them nor split by them",
                s.len()
            ));
        };
        let (mut l, mut r) = (b.clone(), b);
        l[k] = lo;
        r[k] = hi;
        stack.push((l, left));
        stack.push((r, right));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::critical::Critical;
    use super::super::prune::{Limits, pave};
    use super::*;
    use nullspace_codegen::spec::ArmSpec;
    use nullspace_interp::Interpreted;
    use nullspace_runtime::{Joint, JointKind, Task};

    /// The paper's arm at (2, 0): its system, domain and paving.
    fn paper() -> Interpreted<3, 2, 1> {
        let joints = [
            Joint::revolute(3.0),
            Joint::revolute(2.5),
            Joint::revolute(2.0),
        ];
        Interpreted::new(&ArmSpec::of_joints(Task::Position, &joints), vec![]).unwrap()
    }

    #[test]
    fn a_tampered_paving_fails_the_check() {
        let arm = paper();
        let sys = Critical::<_, 3, 2, 1> {
            arm: &arm,
            target: vec![Interval::point(4.0)],
            periodic: vec![true, true],
        };
        let domain = Critical::<Interpreted<3, 2, 1>, 3, 2, 1>::domain(
            &[JointKind::Revolute; 3],
            &[None; 3],
            10.0,
        );
        let lim = Limits {
            min_width: 1e-9,
            inflation: 1e-7,
            newton_width: 0.05,
            seconds: 60.0,
        };
        let paving = pave(&sys, domain.clone(), &lim).unwrap();
        assert_eq!(verify(&sys, &domain, &paving).unwrap(), Ok(()));
        assert_eq!(paving.zeros.len(), 12);

        // a leaf lost: the rest no longer tiles the domain
        let mut lost = paving.clone();
        lost.excluded.pop();
        assert!(
            verify(&sys, &domain, &lost)
                .unwrap()
                .unwrap_err()
                .contains("tile")
        );

        // a leaf in two places and another of the same size lost: the volumes still add
        // up to the domain's, the tiling does not
        let mut doubled = paving.clone();
        let size = |x: &[Interval]| x.iter().map(|v| v.width()).collect::<Vec<_>>();
        let a = doubled.excluded[0].clone();
        let b = (1..doubled.excluded.len())
            .find(|&i| size(&doubled.excluded[i]) == size(&a))
            .expect("two leaves of one size");
        doubled.excluded[b] = a;
        let volume = |p: &Paving<_>| -> f64 {
            [&p.excluded, &p.covered, &p.undecided, &p.band]
                .into_iter()
                .flatten()
                .map(|x| x.iter().map(|v| v.width()).product::<f64>())
                .sum()
        };
        assert_eq!(volume(&doubled), volume(&paving));
        assert!(
            verify(&sys, &domain, &doubled)
                .unwrap()
                .unwrap_err()
                .contains("tile")
        );

        // a zero's box claimed empty
        let mut hidden = paving.clone();
        let z = hidden.zeros.pop().unwrap();
        hidden.excluded.push(z.tight.clone());
        assert!(verify(&sys, &domain, &hidden).unwrap().is_err());

        // a tight box moved off its proof
        let mut moved = paving.clone();
        for v in &mut moved.zeros[0].tight {
            *v = *v + Interval::point(0.5);
        }
        assert!(
            verify(&sys, &domain, &moved)
                .unwrap()
                .unwrap_err()
                .contains("tight")
        );

        // a proof box widened until it holds two zeros (or fails the test)
        let mut wide = paving.clone();
        wide.zeros[0].proof = domain.clone();
        assert!(
            verify(&sys, &domain, &wide)
                .unwrap()
                .unwrap_err()
                .contains("uniqueness")
        );
    }
}
