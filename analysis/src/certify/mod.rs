//! Certificates: interval branch-and-prune with the Krawczyk test proves every critical
//! point of the criterion on a self-motion manifold (each in a box that holds exactly one,
//! with its Morse index proven where the enclosure allows) and proves the rest of the
//! domain free of them, or lists what it left undecided.
//!
//! The enclosures come from the arm's own solvers run over intervals ([`Enclose`]); the
//! proof rests on them and on the error bound of the sine, cosine, exp and ln used
//! (`nullspace_runtime::Interval`). Every claim is tested again by a separate check
//! before it is reported ([`SystemCertificate::verified`]). `docs/theory.md` says what a
//! certificate proves and on which assumptions.

mod algorithmic;
mod attach;
mod critical;
mod inertia;
mod krawczyk;
mod pivot;
mod prune;
mod verify;

use nalgebra::SVector;
use nullspace_runtime::{Enclose, Extremum, Interval, PlanarArm};

pub(crate) use attach::in_words;
pub use attach::{Matched, StudyCertificate};

use crate::AnalysisError;
use prune::{Limits, pave};

/// How far a certificate subdivides, and for how long.
///
/// # Example
/// ```
/// let o = nullspace_analysis::CertifyOptions::default();
/// assert!(o.min_width > 0.0 && o.seconds > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CertifyOptions {
    /// Boxes narrower than this (radians, or length units for a prismatic joint) in
    /// every coordinate are left undecided.
    pub min_width: f64,
    /// The time budget of one system's search, in seconds; what is left then is
    /// undecided (the separate check after it re-runs what was decided, which takes up to
    /// about as long again).
    pub seconds: f64,
    /// The range ±span of a prismatic joint without limits (the certificate covers it).
    pub prismatic_span: f64,
    /// The algorithmic singular points' band: boxes where D = det(J Jᵀ) < this · L⁴
    /// are left out ([`certify_algorithmic_points`]).
    pub singular_band: f64,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            min_width: 1e-9,
            seconds: 300.0,
            prismatic_span: 10.0,
            singular_band: 1e-6,
        }
    }
}

/// One box proven to hold exactly one solution.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CertifiedBox {
    /// Lower corner over θ2…θn (θ1 = 0: the quotient by the base rotation).
    pub lo: Vec<f64>,
    /// Upper corner.
    pub hi: Vec<f64>,
    /// A configuration of the solution, from the midpoint of a tighter box around it:
    /// for critical points θ1 turned so that the tip reaches the target; for
    /// algorithmic singular points θ1 = 0.
    pub theta: Vec<f64>,
    /// The criterion there.
    pub criterion: f64,
    /// |f(θ)|: the radius of the targets whose manifold holds the solution.
    pub radius: f64,
    /// The Morse index (negative eigenvalues of ZᵀBZ), proven over the box; `None` if
    /// the enclosure could not decide it, or for an algorithmic singular point (ZᵀBZ is
    /// singular there).
    pub index: Option<usize>,
    /// What the index says: a maximum (index r), a minimum (0), a saddle, or
    /// `Degenerate` where it is unproven (always, for an algorithmic singular point: a
    /// degenerate critical point of the criterion on its manifold).
    pub kind: Extremum,
}

impl CertifiedBox {
    fn new<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        arm: &A,
        proof: &[Interval],
        theta: &SVector<f64, N>,
        index: Option<usize>,
        kind: Extremum,
    ) -> Self {
        CertifiedBox {
            lo: proof.iter().map(|v| v.lo).collect(),
            hi: proof.iter().map(|v| v.hi).collect(),
            criterion: arm.criterion(theta),
            radius: arm.position(theta).norm(),
            theta: theta.iter().copied().collect(),
            index,
            kind,
        }
    }
}

/// The certificate of one square system over the quotient's domain.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SystemCertificate {
    /// The system, in words.
    pub system: String,
    /// The domain over θ2…θn: (lo, hi) per coordinate.
    pub domain: Vec<(f64, f64)>,
    /// The solutions, each in a box proven to hold exactly one, largest criterion first.
    pub boxes: Vec<CertifiedBox>,
    /// The volume of the domain proven free of solutions other than those in `boxes`.
    pub excluded_volume: f64,
    /// The volume left undecided (0 for a complete certificate).
    pub undecided_volume: f64,
    /// How many boxes were left undecided.
    pub undecided_boxes: usize,
    /// The band left out on purpose, in words (system (b): near the kinematic
    /// singularities), or `None`.
    pub band: Option<String>,
    /// Its volume (within the domain): not searched, and not counted as undecided.
    pub band_volume: f64,
    /// The band's bound δ: every box left out has D = det(J Jᵀ) < δ all over it, so a
    /// configuration with D ≥ δ is outside the band.
    pub band_threshold: Option<f64>,
    /// Solutions whose tight boxes overlap without either proof holding the other: one
    /// solution or two, undecided (0 in every case seen).
    pub ambiguous: usize,
    /// Boxes the search processed.
    pub boxes_processed: usize,
    /// Wall time of the search and the check, in seconds.
    pub seconds: f64,
    /// The separate check: `None` if every claim passed again, or the first that did not.
    pub verified: Option<String>,
}

impl SystemCertificate {
    /// Whether it proves that `boxes` are all the solutions (outside the `band`, if
    /// any): nothing undecided, nothing ambiguous, every claim checked again.
    pub fn is_complete(&self) -> bool {
        self.undecided_boxes == 0 && self.ambiguous == 0 && self.verified.is_none()
    }

    /// Whether every box's index is proven.
    pub fn indices_proven(&self) -> bool {
        self.boxes.iter().all(|b| b.index.is_some())
    }
}

fn kind(index: Option<usize>, r: usize) -> Extremum {
    match index {
        Some(k) if k == r => Extremum::Maximum,
        Some(0) => Extremum::Minimum,
        Some(_) => Extremum::Saddle,
        None => Extremum::Degenerate,
    }
}

/// Certifies the critical points of the criterion on the self-motion manifold of the
/// target `x`: [the target's invariants ; Z_Pᵀ∇C] = 0 over the θ1-quotient, C = D =
/// det(J Jᵀ) for the manipulability (the same points and indices where D > 0). The
/// invariants are |p|² = |x|² for a position target (x, y) and, for a pose target
/// (x, y, φ), the tip along and across the last link's direction e = (cos φ, sin φ):
/// p·e and p × e.
///
/// Needs a revolute first joint (the quotient); a prismatic base is a typed error, not a
/// weaker result.
///
/// # Example
/// ```
/// use nullspace_analysis::{CertifyOptions, certify_critical_points};
/// use nullspace_codegen::spec::ArmSpec;
/// use nullspace_interp::Interpreted;
/// use nullspace_runtime::{Joint, SVector, Task};
/// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(3.0), Joint::revolute(2.5), Joint::revolute(2.0)]);
/// let arm = Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap();
/// let c = certify_critical_points(&arm, &SVector::from([2.0, 0.0]), &CertifyOptions::default()).unwrap();
/// assert!(c.is_complete() && c.indices_proven());
/// assert_eq!(c.boxes.len(), 12); // the paper's arm: all 12, proven
/// ```
pub fn certify_critical_points<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    options: &CertifyOptions,
) -> Result<SystemCertificate, AnalysisError>
where
    A: Enclose<N, M, R> + PlanarArm<N, M, R> + Sync,
{
    certifiable(arm, options)?;
    if !x.iter().all(|v| v.is_finite()) {
        return Err(AnalysisError::NonFinite { what: "the target" });
    }
    let kinds = arm.joint_kinds();
    let started = std::time::Instant::now();
    let sys = critical::Critical::<A, N, M, R> {
        arm,
        target: critical::invariants(&x.map(Interval::point)),
        periodic: periodic(&kinds),
    };
    let domain = critical::Critical::<A, N, M, R>::domain(
        &kinds,
        &arm.joint_limits(),
        options.prismatic_span,
    );
    let limits = limits(options);
    let paving = pave(&sys, domain.clone(), &limits)?;
    let verified = verify::verify(&sys, &domain, &paving)?.err();
    let boxes = paving
        .zeros
        .iter()
        .map(|z| {
            let index = inertia::proven_index(&critical::reduced_hessian(arm, &z.tight, z.choice));
            let theta = configuration(arm, &z.tight, x);
            CertifiedBox::new(arm, &z.proof, &theta, index, kind(index, R))
        })
        .collect();
    Ok(assemble(
        "critical points: [|p|² − |x|² ; Z_Pᵀ∇C] = 0 on the θ1-quotient",
        &domain,
        &paving,
        boxes,
        None,
        verified,
        started,
    ))
}

/// Certifies the algorithmic singular points of a position arm on its θ1-quotient:
/// [Z_Pᵀ∇C ; det(Z_Pᵀ (D B) Z_P)] = 0 (the paper's Fig. 3 points, for every target at
/// once: each solution's `radius` is the |x| whose manifold holds it). Near the
/// kinematic singularities the system is degenerate (for the manipulability g = 0 on
/// the whole set D = 0), so the boxes where D = det(J Jᵀ) < `singular_band` · L⁴ (L
/// bounds |f| over the domain) are left out and reported as the certificate's `band`.
///
/// # Errors
/// [`AnalysisError::NotCertifiable`] for a pose task ([`certify_critical_points`] covers
/// those) or a prismatic base; [`AnalysisError::InvalidOption`] for options out of range.
///
/// # Example
/// ```
/// use nullspace_analysis::{CertifyOptions, certify_algorithmic_points};
/// use nullspace_codegen::spec::ArmSpec;
/// use nullspace_interp::Interpreted;
/// use nullspace_runtime::{Joint, Task};
/// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(3.0), Joint::revolute(2.5), Joint::revolute(2.0)]);
/// let arm = Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap();
/// let c = certify_algorithmic_points(&arm, &CertifyOptions::default()).unwrap();
/// assert!(c.is_complete() && c.band.is_some());
/// assert!(c.boxes.iter().all(|b| b.radius > 0.0 && b.index.is_none()));
/// ```
pub fn certify_algorithmic_points<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    options: &CertifyOptions,
) -> Result<SystemCertificate, AnalysisError>
where
    A: Enclose<N, M, R> + PlanarArm<N, M, R> + Sync,
{
    certifiable(arm, options)?;
    if M != 2 {
        return Err(AnalysisError::NotCertifiable(ALGORITHMIC_POSE.into()));
    }
    let started = std::time::Instant::now();
    let kinds = arm.joint_kinds();
    let domain = critical::Critical::<A, N, M, R>::domain(
        &kinds,
        &arm.joint_limits(),
        options.prismatic_span,
    );
    // L ≥ |f| over the whole domain: the enclosure of f over it
    let p = arm.enclose_position(&critical::point::<N>(&domain));
    let reach = p[0].mag().hypot(p[1].mag());
    let delta = options.singular_band * reach.powi(4);
    let sys = algorithmic::Algorithmic::<A, N, M, R> {
        arm,
        periodic: periodic(&kinds),
        delta,
    };
    let paving = pave(&sys, domain.clone(), &limits(options))?;
    let verified = verify::verify(&sys, &domain, &paving)?.err();
    let boxes = paving
        .zeros
        .iter()
        .map(|z| {
            let theta =
                SVector::<f64, N>::from_fn(|k, _| if k == 0 { 0.0 } else { z.tight[k - 1].mid() });
            CertifiedBox::new(arm, &z.proof, &theta, None, Extremum::Degenerate)
        })
        .collect();
    Ok(assemble(
        "algorithmic singular points: [Z_Pᵀ∇C ; det Z_Pᵀ(D B)Z_P] = 0 on the θ1-quotient",
        &domain,
        &paving,
        boxes,
        Some((
            format!(
                "D = det(J Jᵀ) < {delta:.3e} ({:e} L⁴, L = {reach:.4}): within about {:.1e} rad of a kinematic singularity",
                options.singular_band,
                options.singular_band.sqrt()
            ),
            delta,
        )),
        verified,
        started,
    ))
}

/// Why a pose task's algorithmic singular points have no certificate.
pub(crate) const ALGORITHMIC_POSE: &str = "the algorithmic system is built for position tasks only (a pose task's set is a curve at r = 1)";

/// Whether [`certify_critical_points`] covers `arm` with `options` (and
/// [`certify_algorithmic_points`] too, for a position task): what a caller checks before
/// the work that a certificate would follow.
///
/// # Errors
/// [`AnalysisError::NotCertifiable`] for a prismatic base, or a criterion that depends on
/// θ1 (the quotient by the base rotation would then be wrong: a joint-limit criterion with
/// limits on the first joint); [`AnalysisError::InvalidOption`] for options that are not
/// positive.
///
/// # Example
/// ```
/// use nullspace_analysis::{AnalysisError, CertifyOptions, certifiable};
/// use nullspace_codegen::spec::ArmSpec;
/// use nullspace_interp::Interpreted;
/// use nullspace_runtime::{Joint, Task};
/// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(3.0), Joint::revolute(2.5), Joint::revolute(2.0)]);
/// assert!(certifiable(&Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap(), &CertifyOptions::default()).is_ok());
/// let base = [Joint::prismatic(0.0), Joint::revolute(1.0), Joint::revolute(1.0)];
/// let slider = Interpreted::<3, 2, 1>::new(&ArmSpec::of_joints(Task::Position, &base), vec![]).unwrap();
/// let e = certifiable(&slider, &CertifyOptions::default());
/// assert!(matches!(e, Err(AnalysisError::NotCertifiable(_))));
/// ```
pub fn certifiable<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    options: &CertifyOptions,
) -> Result<(), AnalysisError>
where
    A: Enclose<N, M, R> + PlanarArm<N, M, R> + Sync,
{
    if arm.joint_kinds()[0] != nullspace_runtime::JointKind::Revolute {
        return Err(AnalysisError::NotCertifiable(
            "a certificate works on the quotient by the base rotation, which needs a revolute first joint".into(),
        ));
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(positive(options.min_width)
        && positive(options.seconds)
        && positive(options.prismatic_span)
        && positive(options.singular_band))
    {
        return Err(AnalysisError::InvalidOption(
            "certify: min_width, seconds, prismatic_span and singular_band must be positive".into(),
        ));
    }
    if !base_free(arm, options) {
        return Err(AnalysisError::NotCertifiable(
            "the criterion depends on θ1 (limits on the first joint?), so the quotient by the base rotation does not hold".into(),
        ));
    }
    Ok(())
}

/// Whether the certified function is proven not to depend on θ1: its θ1 derivative,
/// enclosed over every θ1 and the whole domain of θ2…θn, is exactly 0 (the generated
/// kinematics build the invariant quantities without θ1, so their θ1 derivatives are
/// zeros, not cancellations).
fn base_free<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    options: &CertifyOptions,
) -> bool
where
    A: Enclose<N, M, R> + PlanarArm<N, M, R> + Sync,
{
    use nullspace_runtime::Jet;
    let domain = critical::Critical::<A, N, M, R>::domain(
        &arm.joint_kinds(),
        &arm.joint_limits(),
        options.prismatic_span,
    );
    let q = SVector::<Jet<Interval, 1>, N>::from_fn(|k, _| match k {
        0 => Jet::variable(
            Interval::new(-core::f64::consts::PI, core::f64::consts::PI),
            0,
        ),
        _ => Jet::constant(domain[k - 1]),
    });
    let d = arm.enclose(&q, false).value.d[0];
    d.lo == 0.0 && d.hi == 0.0
}

/// Which of θ2…θn are angles (their boxes wrap modulo 2π).
fn periodic(kinds: &[nullspace_runtime::JointKind]) -> Vec<bool> {
    kinds[1..]
        .iter()
        .map(|k| *k == nullspace_runtime::JointKind::Revolute)
        .collect()
}

fn limits(options: &CertifyOptions) -> Limits {
    Limits {
        min_width: options.min_width,
        inflation: 1e-7,
        newton_width: 0.05,
        seconds: options.seconds,
    }
}

/// The certificate of a paving: its boxes largest criterion first, its volumes.
fn assemble<C>(
    system: &str,
    domain: &[Interval],
    paving: &prune::Paving<C>,
    mut boxes: Vec<CertifiedBox>,
    band: Option<(String, f64)>,
    verified: Option<String>,
    started: std::time::Instant,
) -> SystemCertificate {
    boxes.sort_by(|a, b| {
        b.criterion.total_cmp(&a.criterion).then(
            a.lo.partial_cmp(&b.lo)
                .unwrap_or(core::cmp::Ordering::Equal),
        )
    });
    let volume = |bs: &[Vec<Interval>]| -> f64 {
        bs.iter()
            .map(|b| b.iter().map(|v| v.hi - v.lo).product::<f64>())
            .fold(0.0, |s, v| s + v)
    };
    let whole: f64 = domain.iter().map(|v| v.hi - v.lo).product();
    let (undecided_volume, band_volume) = (volume(&paving.undecided), volume(&paving.band));
    SystemCertificate {
        system: system.into(),
        domain: domain.iter().map(|v| (v.lo, v.hi)).collect(),
        boxes,
        excluded_volume: whole - undecided_volume - band_volume,
        undecided_volume,
        undecided_boxes: paving.undecided.len(),
        band_threshold: band.as_ref().map(|(_, delta)| *delta),
        band: band.map(|(words, _)| words),
        band_volume,
        ambiguous: paving.ambiguous,
        boxes_processed: paving.boxes,
        seconds: started.elapsed().as_secs_f64(),
        verified,
    }
}

/// The configuration at the middle of `tight` (θ1 = 0 there), turned by θ1 so that the
/// tip points at x: a revolute base turns the whole arm.
fn configuration<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    tight: &[Interval],
    x: &SVector<f64, M>,
) -> SVector<f64, N> {
    let mut q = SVector::<f64, N>::from_fn(|k, _| if k == 0 { 0.0 } else { tight[k - 1].mid() });
    let p = arm.position(&q);
    let turn = x[1].atan2(x[0]) - p[1].atan2(p[0]);
    q[0] = crate::wrap(turn);
    q
}
