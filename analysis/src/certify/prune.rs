//! Branch and prune: every box of the domain is proven empty, proven to hold exactly
//! one zero (then the zero's box is kept), or split, until boxes reach a width below
//! which they are left undecided (or the time runs out).
//!
//! A zero on a face of the subdivision cannot be proven by a box with that face (K(X)
//! holds the zero, which is not interior); so a box that stays undecided is given a
//! second chance: Newton from its midpoint, and the Krawczyk test on a small box around
//! the approximate zero (ε-inflation, Rump 1983), which may reach across faces. A box
//! inside a proven zero's box holds that zero only, and is dropped.

use std::time::Instant;

use nullspace_runtime::Interval;

use crate::AnalysisError;

use super::krawczyk::{BoxSystem, Screen, Verdict, krawczyk, newton};

/// When to stop splitting.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    /// Boxes narrower than this in every coordinate are left undecided.
    pub min_width: f64,
    /// Half the width of the box built around an approximate zero.
    pub inflation: f64,
    /// Boxes at most this wide (in every coordinate) try ε-inflation.
    pub newton_width: f64,
    /// Time budget.
    pub seconds: f64,
}

/// A proven zero: the box where it is the only one, and a tight box around it.
#[derive(Clone, Debug)]
pub(crate) struct Zero<C> {
    /// Exactly one zero of F lies in it.
    pub proof: Vec<Interval>,
    /// The zero lies in it (K iterated), inside `proof` up to a shift by 2π.
    pub tight: Vec<Interval>,
    /// The system's choice on `proof`.
    pub choice: C,
    /// Other proven boxes whose one zero is this one (found again from another box),
    /// with their choices: leaves inside them are covered too.
    pub also: Vec<(Vec<Interval>, C)>,
}

impl<C> Zero<C> {
    /// Every box proven to hold this zero and no other.
    pub fn proofs(&self) -> impl Iterator<Item = &Vec<Interval>> {
        core::iter::once(&self.proof).chain(self.also.iter().map(|(b, _)| b))
    }
}

/// What the search decided.
#[derive(Clone, Debug)]
pub(crate) struct Paving<C> {
    pub zeros: Vec<Zero<C>>,
    /// Leaves proven to hold no zero.
    pub excluded: Vec<Vec<Interval>>,
    /// Leaves inside a zero's proof box: they hold that zero and no other.
    pub covered: Vec<Vec<Interval>>,
    /// Leaves left undecided.
    pub undecided: Vec<Vec<Interval>>,
    /// Leaves in the system's excluded band ([`BoxSystem::band`]): not searched, and said so.
    pub band: Vec<Vec<Interval>>,
    /// Zeros whose tight boxes overlap another's without either proof containing the
    /// other: possibly one zero, possibly two.
    pub ambiguous: usize,
    /// Boxes processed.
    pub boxes: usize,
    pub seconds: f64,
}

/// Whether `inner` lies in `outer` shifted by a multiple of 2π along the periodic axes.
pub(crate) fn inside_mod(inner: &[Interval], outer: &[Interval], periodic: &[bool]) -> bool {
    use core::f64::consts::TAU;
    inner.iter().zip(outer).zip(periodic).all(|((i, o), &p)| {
        let shifts: &[f64] = if p { &[0.0, TAU, -TAU] } else { &[0.0] };
        shifts
            .iter()
            .any(|&s| i.subset_of(Interval::new(o.lo + s, o.hi + s).inflate(0.0)))
    })
}

/// Whether two boxes meet, up to shifts by 2π along the periodic axes.
fn meet_mod(a: &[Interval], b: &[Interval], periodic: &[bool]) -> bool {
    use core::f64::consts::TAU;
    a.iter().zip(b).zip(periodic).all(|((x, y), &p)| {
        let shifts: &[f64] = if p { &[0.0, TAU, -TAU] } else { &[0.0] };
        shifts
            .iter()
            .any(|&s| x.intersect(Interval::new(y.lo + s, y.hi + s)).is_some())
    })
}

/// K iterated on a proven box: a tight box around its zero.
fn tighten<S: BoxSystem>(sys: &S, mut x: Vec<Interval>, choice: S::Choice) -> Vec<Interval> {
    for _ in 0..8 {
        match krawczyk(sys, &x, Some(choice)).map(|(v, _, _)| v) {
            Some(Verdict::Unique(k) | Verdict::Contracted(k)) => {
                let k: Vec<Interval> = k
                    .iter()
                    .zip(&x)
                    .map(|(k, x)| k.intersect(*x).unwrap_or(*x))
                    .collect();
                let shrunk = k.iter().zip(&x).any(|(k, x)| k.width() < 0.5 * x.width());
                x = k;
                if !shrunk {
                    break;
                }
            }
            _ => break,
        }
    }
    x
}

/// What one box became.
enum Step<C> {
    Excluded,
    Known,
    Split(Vec<Vec<Interval>>),
    Proven(Zero<C>, Vec<Vec<Interval>>),
    Undecided,
    Band,
}

pub(crate) fn widest(x: &[Interval]) -> usize {
    (0..x.len())
        .max_by(|&a, &b| x[a].width().total_cmp(&x[b].width()))
        .unwrap_or(0)
}

fn split(x: &[Interval], k: usize) -> Vec<Vec<Interval>> {
    let (a, b) = x[k].bisect();
    let (mut l, mut r) = (x.to_vec(), x.to_vec());
    l[k] = a;
    r[k] = b;
    vec![l, r]
}

/// A box around Newton's zero from `x`'s midpoint, proven, if it can be.
fn inflate<S: BoxSystem>(
    sys: &S,
    x: &[Interval],
    choice: S::Choice,
    lim: &Limits,
) -> Option<Zero<S::Choice>> {
    let p = newton(sys, x, choice)?;
    // only a zero near this box is this box's business
    let near = p
        .iter()
        .zip(x)
        .all(|(v, xi)| xi.inflate(xi.width() + lim.inflation).contains(*v));
    if !near {
        return None;
    }
    let y: Vec<Interval> = p
        .iter()
        .map(|&v| Interval::point(v).inflate(lim.inflation))
        .collect();
    match krawczyk(sys, &y, None)? {
        (Verdict::Unique(_), c, _) => Some(Zero {
            tight: tighten(sys, y.clone(), c),
            proof: y,
            choice: c,
            also: vec![],
        }),
        _ => None,
    }
}

fn step<S: BoxSystem>(
    sys: &S,
    x: Vec<Interval>,
    known: &[Zero<S::Choice>],
    lim: &Limits,
) -> Step<S::Choice> {
    let periodic = sys.periodic();
    if known
        .iter()
        .any(|z| z.proofs().any(|p| inside_mod(&x, p, periodic)))
    {
        return Step::Known;
    }
    let Screen::Open { linear, axis } = sys.screen(&x) else {
        return Step::Excluded;
    };
    if sys.band(&x) {
        return Step::Band;
    }
    let small = x.iter().all(|v| v.width() <= lim.min_width);
    if !linear && !small {
        // the rows' smear, unless it names a coordinate already at the floor
        let k = axis
            .filter(|&k| x[k].width() > lim.min_width)
            .unwrap_or_else(|| widest(&x));
        return Step::Split(split(&x, k));
    }
    // (contraction, K(X) ∩ X, is left to `tighten`: cutting boxes by it saved 0.4–10 % of
    // them on the example arms, not worth a second kind of record for the check)
    let Some((verdict, choice, axis)) = krawczyk(sys, &x, None) else {
        // no pivot over the whole box
        return if small {
            Step::Undecided
        } else {
            Step::Split(split(&x, widest(&x)))
        };
    };
    match verdict {
        Verdict::Empty => return Step::Excluded,
        Verdict::Unique(_) => {
            let zero = Zero {
                tight: tighten(sys, x.clone(), choice),
                proof: x,
                choice,
                also: vec![],
            };
            return Step::Proven(zero, vec![]);
        }
        Verdict::Contracted(_) | Verdict::Unknown => {}
    }
    if x.iter().all(|v| v.width() <= lim.newton_width)
        && let Some(z) = inflate(sys, &x, choice, lim)
    {
        let rest = if inside_mod(&x, &z.proof, periodic) {
            vec![]
        } else {
            split(&x, axis)
        };
        return Step::Proven(z, rest);
    }
    if x.iter().all(|v| v.width() <= lim.min_width) {
        return Step::Undecided;
    }
    Step::Split(split(&x, axis))
}

/// Adds `z` unless it is a zero already known; counts the undecidable overlaps.
fn record<C: Clone>(
    zeros: &mut Vec<Zero<C>>,
    z: Zero<C>,
    periodic: &[bool],
    ambiguous: &mut usize,
) {
    for old in zeros.iter_mut() {
        // one proof box holds the other's zero: the same zero
        if inside_mod(&z.tight, &old.proof, periodic) || inside_mod(&old.tight, &z.proof, periodic)
        {
            old.also.push((z.proof, z.choice));
            return;
        }
        if meet_mod(&z.tight, &old.tight, periodic) {
            *ambiguous += 1;
        }
    }
    zeros.push(z);
}

/// Paves `domain`: every zero of the system in it proven, the rest proven empty or
/// left undecided. Boxes are processed a batch at a time in parallel, and merged in
/// order, so the result does not depend on the threads.
pub(crate) fn pave<S: BoxSystem>(
    sys: &S,
    domain: Vec<Interval>,
    lim: &Limits,
) -> Result<Paving<S::Choice>, AnalysisError> {
    let start = Instant::now();
    let periodic = sys.periodic().to_vec();
    let mut queue = vec![domain];
    let mut out = Paving {
        zeros: Vec::new(),
        excluded: Vec::new(),
        covered: Vec::new(),
        undecided: Vec::new(),
        band: Vec::new(),
        ambiguous: 0,
        boxes: 0,
        seconds: 0.0,
    };
    while !queue.is_empty() {
        if start.elapsed().as_secs_f64() > lim.seconds {
            out.undecided.append(&mut queue);
            break;
        }
        // depth first within a batch keeps the queue short
        let take = queue.len().min(256);
        let batch: Vec<Vec<Interval>> = queue.split_off(queue.len() - take);
        out.boxes += batch.len();
        let steps: Vec<Step<S::Choice>> = crate::interrupt::map(batch.len(), |i| {
            step(sys, batch[i].clone(), &out.zeros, lim)
        })?;
        for (x, s) in batch.into_iter().zip(steps) {
            match s {
                Step::Excluded => out.excluded.push(x),
                Step::Known => out.covered.push(x),
                Step::Undecided => out.undecided.push(x),
                Step::Band => out.band.push(x),
                Step::Split(children) => queue.extend(children),
                Step::Proven(z, rest) => {
                    if rest.is_empty() {
                        out.covered.push(x);
                    }
                    record(&mut out.zeros, z, &periodic, &mut out.ambiguous);
                    queue.extend(rest);
                }
            }
        }
    }
    out.seconds = start.elapsed().as_secs_f64();
    Ok(out)
}
