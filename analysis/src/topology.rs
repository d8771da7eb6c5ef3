//! The topology of a self-motion manifold where it is known in closed form, and the
//! Morse inequalities that the critical points of a criterion on it must satisfy.
//!
//! With every joint revolute, the link directions φᵢ = θ₁ + … + θᵢ turn the self-motion
//! manifold {θ : f(θ) = x} of a position target x ≠ 0 into the closed planar (n+1)-gons
//! with sides ℓ = (|a₁|, …, |aₙ|, |x|) modulo rotation (the last side is −x, which fixes
//! the rotation): the planar polygon space M_ℓ, of dimension r = n − 2. For a pose task
//! with a revolute last joint the wrist w = x − aₙ(cos φ, sin φ) reduces it to the first
//! n − 1 joints at w. Farber and Schütz (*Homology of planar polygon spaces*, Geom.
//! Dedicata 125, 2007) give its homology for generic ℓ: free, of rank b_k = a_k + a_{r−k}.

use nalgebra::SVector;

use nullspace_runtime::{JointKind, PlanarArm};

/// The side lengths whose signed sums ±ℓ₁ ± … ± ℓ_N vanish within this share of Σℓ count
/// as not generic: x is then (to rounding) the image of a kinematic singularity.
pub const GENERIC_TOLERANCE: f64 = 1e-9;

/// Whether no subset of the sides sums to exactly half the perimeter (to
/// [`GENERIC_TOLERANCE`]): then M_ℓ is a smooth closed manifold. A subset with equal
/// sums inside and outside is a collinear closed polygon, a kinematic singularity.
///
/// # Example
/// ```
/// use nullspace_analysis::is_generic;
/// assert!(is_generic(&[3.0, 2.5, 2.0, 2.0]));
/// assert!(!is_generic(&[1.0, 1.0, 1.0, 1.0])); // 1 + 1 = 1 + 1: a folded square
/// ```
pub fn is_generic(sides: &[f64]) -> bool {
    let total: f64 = sides.iter().sum();
    let n = sides.len();
    // the complement of a subset gives the same sum with the other sign: half suffice
    (0u32..1 << n.saturating_sub(1)).all(|mask| {
        let inside: f64 = (0..n)
            .filter(|&i| mask >> i & 1 == 1)
            .map(|i| sides[i])
            .sum();
        (2.0 * inside - total).abs() > GENERIC_TOLERANCE * total
    })
}

/// The Betti numbers b₀, …, b_r of the planar polygon space M_ℓ with these sides
/// (r = N − 3 for N sides), by Farber–Schütz: b_k = a_k + a_{r−k}, where a_k counts the
/// short subsets of size k + 1 that contain a longest side (short: its sides sum to less
/// than the others'). `None` where ℓ is not [generic](is_generic) or M_ℓ is empty (some
/// side at least as long as all the others together), or for fewer than four sides.
///
/// # Example
/// ```
/// use nullspace_analysis::polygon_betti;
/// // the equilateral pentagon: a closed surface of genus 4, χ = 1 − 8 + 1 = −6
/// assert_eq!(polygon_betti(&[1.0; 5]), Some(vec![1, 8, 1]));
/// // the paper's arm at (2, 0): one loop
/// assert_eq!(polygon_betti(&[3.0, 2.5, 2.0, 2.0]), Some(vec![1, 1]));
/// ```
pub fn polygon_betti(sides: &[f64]) -> Option<Vec<usize>> {
    let n = sides.len();
    if !(4..=20).contains(&n) || sides.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return None;
    }
    let total: f64 = sides.iter().sum();
    let longest = (0..n).max_by(|&i, &j| sides[i].total_cmp(&sides[j]))?;
    if 2.0 * sides[longest] >= total || !is_generic(sides) {
        return None;
    }
    let r = n - 3;
    let mut a = vec![0usize; r + 1];
    for mask in 0u32..1 << n {
        if mask >> longest & 1 == 0 {
            continue;
        }
        let size = mask.count_ones() as usize;
        let inside: f64 = (0..n)
            .filter(|&i| mask >> i & 1 == 1)
            .map(|i| sides[i])
            .sum();
        if 2.0 * inside < total && size <= r + 1 {
            a[size - 1] += 1;
        }
    }
    Some((0..=r).map(|k| a[k] + a[r - k]).collect())
}

/// Σ(−1)^k b_k.
///
/// # Example
/// ```
/// assert_eq!(nullspace_analysis::euler_characteristic(&[1, 8, 1]), -6);
/// ```
pub fn euler_characteristic(betti: &[usize]) -> i64 {
    betti
        .iter()
        .enumerate()
        .map(|(k, &b)| if k % 2 == 0 { b as i64 } else { -(b as i64) })
        .sum()
}

/// The Betti numbers of the self-motion manifold of the target `x` ((x, y) or (x, y, φ)),
/// or why they are not known: the arm has a prismatic joint (the manifold is not
/// compact, and with limits has a boundary), the criterion is not 2π-periodic in the
/// joints (Morse theory on the closed manifold does not apply to it), a link has zero
/// length, or the target is not generic.
///
/// Works on any [`PlanarArm`]: the side lengths come from J at θ = 0 (with every joint
/// revolute, J's column j is R90·p_j, p_j the vector from joint j to the tip, so
/// |a_j| = |p_j − p_{j+1}|), and periodicity is checked numerically: H(θ + 2π e_i) = H(θ)
/// to 1e-12 relative at three quasi-random configurations, for every revolute joint i.
///
/// # Errors
/// [`NoBetti`]: why no Betti numbers apply.
///
/// # Example
/// ```
/// use nullspace_runtime::{Criterion, DhArm, Joint, Measure, Task};
/// use nullspace_analysis::{NoBetti, manifold_betti};
/// let four = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.2), Joint::revolute(1.0), Joint::revolute(0.8), Joint::revolute(0.6)]).unwrap();
/// assert_eq!(manifold_betti(&four, &[1.7, 0.0].into()), Ok(vec![1, 4, 1]));
/// let mixed = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0), Joint::prismatic(0.5), Joint::revolute(0.8), Joint::revolute(0.6)]).unwrap();
/// assert_eq!(manifold_betti(&mixed, &[1.7, 0.0].into()), Err(NoBetti::Prismatic));
/// let limited = four.with_limits([None, Some((-2.0, 2.0)), None, None]).unwrap()
///     .with_criterion(Criterion::Measure(Measure::JointLimits)).unwrap();
/// assert_eq!(manifold_betti(&limited, &[1.7, 0.0].into()), Err(NoBetti::NotPeriodic));
/// ```
pub fn manifold_betti<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
) -> Result<Vec<usize>, NoBetti> {
    if !periodic(arm) {
        return Err(NoBetti::NotPeriodic);
    }
    if arm.joint_kinds().contains(&JointKind::Prismatic) {
        return Err(NoBetti::Prismatic);
    }
    let q0 = SVector::<f64, N>::zeros();
    let j = arm.jacobian(&q0);
    // p_j from column j: R90⁻¹ (a, b) = (b, −a)
    let p = |c: usize| SVector::<f64, 2>::new(j[(1, c)], -j[(0, c)]);
    let (chain, reach) = if M == 3 {
        // the last link points along φ: p_n at φ is p_n(0) turned by φ − φ(0)
        let turn = x[2] - arm.position(&q0)[2];
        let pn = nalgebra::Rotation2::new(turn) * p(N - 1);
        (N - 1, SVector::<f64, 2>::new(x[0], x[1]) - pn)
    } else {
        (N, SVector::<f64, 2>::new(x[0], x[1]))
    };
    // side c is |p_c − p_{c+1}| (p_n = 0 past the tip)
    let mut sides: Vec<f64> = (0..chain)
        .map(|c| {
            (p(c)
                - if c + 1 < N {
                    p(c + 1)
                } else {
                    SVector::zeros()
                })
            .norm()
        })
        .collect();
    let total: f64 = sides.iter().sum();
    if sides.iter().any(|&s| s <= GENERIC_TOLERANCE * total) {
        return Err(NoBetti::ZeroLength);
    }
    if reach.norm() <= GENERIC_TOLERANCE * total {
        return at_the_base(&sides);
    }
    sides.push(reach.norm());
    if sides.len() < 4 {
        return Err(NoBetti::TooFewJoints);
    }
    closes(&sides)?;
    polygon_betti(&sides).ok_or(NoBetti::NotGeneric)
}

/// Whether the sides close into smooth polygons: `Empty` where one side is longer than
/// all the others together (beyond [`GENERIC_TOLERANCE`]: no polygon closes, the target is
/// out of reach), `NotGeneric` where some signed sum vanishes (the polygons that close
/// include a collinear one, a kinematic singularity).
fn closes(sides: &[f64]) -> Result<(), NoBetti> {
    let total: f64 = sides.iter().sum();
    let longest = sides.iter().copied().fold(0.0, f64::max);
    if 2.0 * longest - total > GENERIC_TOLERANCE * total {
        return Err(NoBetti::Empty);
    }
    if !is_generic(sides) {
        return Err(NoBetti::NotGeneric);
    }
    Ok(())
}

/// The target (or the wrist) at the base: the closed polygons of the links alone, each in
/// every rotation (nothing fixes it now), S¹ × M_ℓ, smooth where ℓ is generic. By
/// Künneth b_k = b_k(M_ℓ) + b_{k−1}(M_ℓ); a generic triangle's M_ℓ is two points (the
/// triangle and its mirror image).
fn at_the_base(sides: &[f64]) -> Result<Vec<usize>, NoBetti> {
    if sides.len() < 3 {
        return Err(NoBetti::TooFewJoints);
    }
    // the links cannot close, or close only folded flat
    closes(sides)?;
    let polygons = match sides.len() {
        3 => vec![2],
        _ => polygon_betti(sides).ok_or(NoBetti::NotGeneric)?,
    };
    Ok((0..=polygons.len())
        .map(|k| {
            polygons.get(k).copied().unwrap_or(0) + k.checked_sub(1).map_or(0, |j| polygons[j])
        })
        .collect())
}

/// Why a self-motion manifold has no Betti numbers here ([`manifold_betti`]).
///
/// # Example
/// ```
/// use nullspace_analysis::NoBetti;
/// assert!(NoBetti::Prismatic.to_string().starts_with("a prismatic joint"));
/// assert!(!NoBetti::NotGeneric.closed_loops_still_count());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoBetti {
    /// The criterion is not 2π-periodic in the joints.
    NotPeriodic,
    /// A joint is prismatic: the manifold is no polygon space, and not compact.
    Prismatic,
    /// A link of zero length turns freely.
    ZeroLength,
    /// Fewer than four sides.
    TooFewJoints,
    /// The target is the image of a kinematic singularity.
    NotGeneric,
    /// The links cannot reach the target (or, at the base, cannot close): the manifold
    /// is empty.
    Empty,
}

impl NoBetti {
    /// Whether a closed component that was traced or meshed still has a known χ that the
    /// critical points must match: yes where only the polygon-space formula fails (a
    /// prismatic joint, a free link); no where the criterion is not a smooth function on
    /// the manifold, or the manifold is not smooth.
    pub fn closed_loops_still_count(self) -> bool {
        matches!(
            self,
            NoBetti::Prismatic | NoBetti::ZeroLength | NoBetti::TooFewJoints
        )
    }
}

impl core::fmt::Display for NoBetti {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            NoBetti::NotPeriodic => "the criterion is not 2π-periodic in the joints (joint limits, or a q[i] outside sin and cos): it is no function on the closed manifold",
            NoBetti::Prismatic => "a prismatic joint: the manifold is no polygon space, and not compact (with limits, it has a boundary)",
            NoBetti::ZeroLength => "a link of zero length turns freely: the manifold is a product with a circle",
            NoBetti::TooFewJoints => "fewer than two redundant joints: no polygon space",
            NoBetti::NotGeneric => "the target is not generic: it is the image of a kinematic singularity (a signed sum ±a₁ ± … ± |x| of the lengths vanishes), where the manifold is not smooth",
            NoBetti::Empty => "the links cannot reach the target (one side of the polygon, a link or |x|, is longer than all the others together): the manifold is empty",
        })
    }
}

/// Whether the arm's criterion repeats with period 2π in every revolute joint, at three
/// quasi-random configurations (see [`manifold_betti`]).
pub(crate) fn periodic<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
) -> bool {
    (1..=3u32).all(|k| {
        // prismatic joints over [−π, π] too: any span would do
        let torus = super::Torus::of_arm(arm);
        let q = torus.halton(k, 0, core::f64::consts::PI);
        let h = arm.criterion(&q);
        (0..N).filter(|&i| torus.is_revolute(i)).all(|i| {
            let mut turned = q;
            turned[i] += core::f64::consts::TAU;
            let ht = arm.criterion(&turned);
            (h - ht).abs() <= 1e-12 * h.abs().max(ht.abs()).max(f64::MIN_POSITIVE)
        })
    })
}

/// The outcome of checking the critical points found on a manifold against its topology.
///
/// # Example
/// ```
/// use nullspace_analysis::{TopologyCheck, morse_check};
/// assert_eq!(morse_check(&[1, 1], &[2, 2]), TopologyCheck::Consistent);
/// let missing = morse_check(&[1, 8, 1], &[1, 6, 1]);
/// assert!(missing.to_string().starts_with("incomplete: index 1: 6 points found, b₁ = 8 needs at least 8"));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TopologyCheck {
    /// The counts meet every Morse inequality and Σ(−1)^k c_k = χ: a necessary condition
    /// for having every critical point, not a proof (a pair of adjacent index can be
    /// missing together and still pass; only a certificate proves the set).
    Consistent,
    /// Some inequality or χ fails: critical points are missing (or misclassified). Says which.
    Incomplete(String),
    /// No check applies, and why.
    Unchecked(String),
}

impl TopologyCheck {
    /// Whether the counts passed (consistent with the topology, not proven complete).
    pub fn is_consistent(&self) -> bool {
        *self == TopologyCheck::Consistent
    }
}

impl core::fmt::Display for TopologyCheck {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TopologyCheck::Consistent => f.write_str("consistent with the topology"),
            TopologyCheck::Incomplete(why) => write!(f, "incomplete: {why}"),
            TopologyCheck::Unchecked(why) => write!(f, "unchecked: {why}"),
        }
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for TopologyCheck {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

const SUBSCRIPTS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];

/// The Morse inequalities for counts `c` (c_k critical points of index k) of a Morse
/// function on a closed manifold with Betti numbers `b`: c_k ≥ b_k, the strong form
/// Σ_{j≤k} (−1)^{k−j}(c_j − b_j) ≥ 0 for every k, and Σ(−1)^k c_k = χ = Σ(−1)^k b_k.
/// Every failure is named, e.g. "index 1: 4 points found, b₁ = 6 needs at least 6".
pub fn morse_check(b: &[usize], c: &[usize]) -> TopologyCheck {
    if b.len() != c.len() {
        return TopologyCheck::Unchecked(format!(
            "{} Betti numbers for {} index counts",
            b.len(),
            c.len()
        ));
    }
    let mut failures = Vec::new();
    for (k, (&bk, &ck)) in b.iter().zip(c).enumerate() {
        if ck < bk {
            failures.push(format!(
                "index {k}: {ck} points found, b{} = {bk} needs at least {bk}",
                SUBSCRIPTS[k % 10]
            ));
        }
    }
    let mut sum = 0i64;
    for k in 0..b.len() {
        sum = c[k] as i64 - b[k] as i64 - sum;
        if sum < 0 && failures.is_empty() {
            failures.push(format!(
                "the strong Morse inequality up to index {k} fails by {}",
                -sum
            ));
        }
    }
    let (found, chi) = (euler_characteristic(c), euler_characteristic(b));
    if found != chi {
        failures.push(format!("Σ(−1)^k c_k = {found} but χ = {chi}"));
    }
    if failures.is_empty() {
        TopologyCheck::Consistent
    } else {
        TopologyCheck::Incomplete(failures.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force a_k against the formula on a case worked by hand: ℓ = (1.2, 1, 0.8,
    /// 0.6, 1.7), longest 1.7; short subsets holding it: {1.7}, {1.7, 0.8}, {1.7, 0.6}.
    #[test]
    fn four_r_at_1_7_is_a_genus_two_surface() {
        assert_eq!(
            polygon_betti(&[1.2, 1.0, 0.8, 0.6, 1.7]),
            Some(vec![1, 4, 1])
        );
    }

    #[test]
    fn a_nearly_equilateral_triangle_splits_the_space() {
        // three long sides close up only as a near-triangle, turning one way or the other
        assert_eq!(polygon_betti(&[3.0, 3.0, 3.0, 0.5]), Some(vec![2, 2]));
        // two long sides do not: they fold either side of each other along one loop
        assert_eq!(polygon_betti(&[5.0, 4.5, 1.0, 1.0]), Some(vec![1, 1]));
    }

    #[test]
    fn too_long_a_side_leaves_nothing() {
        assert_eq!(polygon_betti(&[10.0, 1.0, 1.0, 1.0]), None);
    }

    /// At the base the manifold is S¹ × M_ℓ; a target a little off the base gives a
    /// tiny side, whose polygon space Farber–Schütz count on its own: the same numbers.
    #[test]
    fn the_base_is_a_circle_times_the_links_polygons() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            0.3 + 2.0 * (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for n in 3..=7 {
            for _ in 0..40 {
                let sides: Vec<f64> = (0..n).map(|_| next()).collect();
                let Ok(base) = at_the_base(&sides) else {
                    continue;
                };
                // smaller than every signed sum's distance from 0
                let total: f64 = sides.iter().sum();
                let gap = (0u32..1 << n)
                    .map(|m| {
                        let inside: f64 =
                            (0..n).filter(|&i| m >> i & 1 == 1).map(|i| sides[i]).sum();
                        (2.0 * inside - total).abs()
                    })
                    .fold(f64::INFINITY, f64::min);
                let mut off = sides.clone();
                off.push(0.25 * gap);
                assert_eq!(Some(base.clone()), polygon_betti(&off), "{sides:?}");
                assert_eq!(base.len(), n - 1);
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked}");
        // the paper's arm with its tip at the base: two circles (the triangle 3, 2.5, 2
        // and its mirror image, each turning freely)
        let paper = nullspace_runtime::DhArm::paper();
        assert_eq!(
            manifold_betti(&paper, &SVector::from([0.0, 0.0])),
            Ok(vec![2, 2])
        );
        // folded flat: no smooth manifold; unable to close: none at all
        assert_eq!(at_the_base(&[1.0, 1.0, 2.0]), Err(NoBetti::NotGeneric));
        assert_eq!(at_the_base(&[1.0, 1.0, 3.0]), Err(NoBetti::Empty));
        // the same away from the base: beyond the reach 7.5, and on its boundary
        assert_eq!(
            manifold_betti(&paper, &SVector::from([8.0, 0.0])),
            Err(NoBetti::Empty)
        );
        assert_eq!(
            manifold_betti(&paper, &SVector::from([7.5, 0.0])),
            Err(NoBetti::NotGeneric)
        );
        // a 4R whose first link is longer than the rest: the base is out of reach
        let long = nullspace_runtime::DhArm::<4, 2, 2>::new(
            nullspace_runtime::Task::Position,
            [3.0, 1.0, 0.5, 0.5].map(nullspace_runtime::Joint::revolute),
        )
        .unwrap();
        assert_eq!(
            manifold_betti(&long, &SVector::from([0.0, 0.0])),
            Err(NoBetti::Empty)
        );
    }

    #[test]
    fn strong_inequality_sees_what_the_weak_misses() {
        // c ≥ b everywhere and χ right, but c₁ − c₀ < b₁ − b₀
        let check = morse_check(&[1, 4, 4, 1], &[3, 4, 4, 3]);
        assert!(matches!(check, TopologyCheck::Incomplete(_)), "{check}");
    }
}
