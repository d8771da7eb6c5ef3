//! The self-motion manifold of a target and the critical points of H on it, for any arm:
//! traced loops for r = 1, a mesh (r = 2, where it applies) and projected samples
//! otherwise, with the Morse check of completeness on every closed component.

use nalgebra::SVector;

use super::{
    AnalysisError, CriticalPoint, Manifold, ManifoldMesh, StudyOptions, TopologyCheck,
    TraceOptions, components, critical_points, critical_points_from, index_counts, manifold_betti,
    manifold_mesh, manifold_samples, morse_check, torus_seeds,
};
use nullspace_runtime::{JointKind, PlanarArm};

/// What [`self_motion`] found: the manifold (traced loops for r = 1, a mesh for r = 2)
/// and the critical points of H on it, largest H first, each with its component.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, SVector, Task};
/// use nullspace_analysis::{StudyOptions, self_motion};
/// // a 4R position arm, r = 2: the manifold of (2, 0.5) is one closed surface
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
/// let options = StudyOptions { samples: 64, mesh_grid: 24, ..StudyOptions::paper(4.0) };
/// let s = self_motion(&arm, &SVector::from([2.0, 0.5]), &options).unwrap();
/// let mesh = s.mesh.as_ref().unwrap();
/// assert!(s.points.iter().all(|c| c.component.is_some()));
/// let morse: i64 = s.points.iter().map(|c| if c.index % 2 == 0 { 1 } else { -1 }).sum();
/// assert_eq!(morse, mesh.components.iter().map(|c| c.euler_characteristic()).sum::<i64>());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SelfMotion<const N: usize> {
    /// The traced loops (r = 1; empty otherwise).
    pub manifolds: Vec<Manifold<N>>,
    /// The meshed surface (r = 2 with a revolute base, and a revolute last joint for a
    /// pose task; `None` otherwise).
    pub mesh: Option<ManifoldMesh<N>>,
    /// The critical points.
    pub points: Vec<CriticalPoint<N>>,
    /// The manifold's Betti numbers b_0, …, b_r ([`manifold_betti`]), or why none apply.
    pub betti: Result<Vec<usize>, super::NoBetti>,
    /// How many rounds of seeds the search took (r ≥ 2: at least 2, a passing round and
    /// the quadrupling that confirmed it, at most 4).
    pub rounds: usize,
}

/// Whether the counts of all the points fail the Morse inequalities or χ of the whole
/// manifold (the per-component checks come later, in the study's record).
fn fails_topology<const N: usize>(
    betti: &Result<Vec<usize>, super::NoBetti>,
    points: &[CriticalPoint<N>],
    r: usize,
) -> bool {
    match (betti, index_counts(points.iter(), r)) {
        (Ok(b), Ok(c)) => matches!(morse_check(b, &c), TopologyCheck::Incomplete(_)),
        _ => false,
    }
}

/// The mirror image of q in the line through the origin and x: φᵢ ↦ 2 arg x − φᵢ for the
/// link directions, i.e. θ₁ ↦ 2 arg x − θ₁ and θᵢ ↦ −θᵢ (revolute joints without offsets;
/// prismatic coordinates stay). It reaches x too, and for a criterion symmetric under
/// reflection (every kinematic measure) it is a critical point whenever q is: a seed
/// that finds the partner of a point the samples found alone.
fn mirror<const N: usize>(
    q: &SVector<f64, N>,
    kinds: &[JointKind; N],
    arg: f64,
) -> SVector<f64, N> {
    SVector::from_fn(|i, _| match (i, kinds[i]) {
        (_, JointKind::Prismatic) => q[i],
        (0, JointKind::Revolute) => 2.0 * arg - q[0],
        (_, JointKind::Revolute) => -q[i],
    })
}

/// Σ(−1)^index of the points on each mesh component, against its χ: the components where
/// the two differ (closed, resolved meshes only).
fn mismatched<const N: usize>(mesh: &ManifoldMesh<N>, points: &[CriticalPoint<N>]) -> Vec<usize> {
    if !mesh.resolved {
        return Vec::new();
    }
    (0..mesh.components.len())
        .filter(|&k| {
            let c = &mesh.components[k];
            let sum: i64 = points
                .iter()
                .filter(|p| p.component == Some(k))
                .map(|p| if p.index % 2 == 0 { 1 } else { -1 })
                .sum();
            c.closed && sum != c.euler_characteristic()
        })
        .collect()
}

/// How many times the seeds are quadrupled at most: while a check of the critical points
/// fails, and once more after it passes (a passing count is necessary, not sufficient:
/// points missing in pairs of adjacent index pass it). Three times takes the samples from
/// 512 to 32768, a bounded cost for n ≤ 7 (a 7R arm's 634 points at (2, 0), whose χ the
/// 8192 seeds of one round fewer missed, in about 12 s).
const MORE_SEEDS: usize = 3;

/// The self-motion manifold of `x0` and the critical points of H on it, for any arm:
/// seeded on the θ2–θ3 contours for three revolute joints and a position task, by
/// projected samples otherwise; for r = 1 its loops are traced and g's sign changes
/// refined. For r ≥ 2 Newton on [f − x ; g] = 0 runs from every sample and, for r = 2,
/// from the mesh's critical vertices; where a component's Morse count still differs from
/// its χ, or the counts fail the Morse inequalities of the manifold's Betti numbers
/// ([`manifold_betti`]), the samples are quadrupled and the mirror image of every point
/// found joins the seeds; a round that passes is followed by one more quadrupling, and the
/// search stops when that adds no point (or after three quadruplings). What [`Study::run`](super::Study::run)
/// and [`two_stage`](super::two_stage) start from.
///
/// # Errors
/// [`AnalysisError::Unreachable`] when no seed reaches `x0`; [`AnalysisError::Eval`] if
/// a manifold passes through a kinematic singularity; [`AnalysisError::DegenerateTarget`]
/// where the point the first joints reach is the base.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, SVector, Task};
/// use nullspace_analysis::{StudyOptions, self_motion};
/// // a pose arm, r = 1: traced loops, each with as many maxima as minima
/// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
/// let options = StudyOptions { samples: 64, ..StudyOptions::paper(4.0) };
/// let s = self_motion(&arm, &SVector::from([1.5, 0.5, 0.3]), &options).unwrap();
/// assert!(!s.manifolds.is_empty() && !s.points.is_empty());
/// ```
pub fn self_motion<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x0: &SVector<f64, M>,
    options: &StudyOptions,
) -> Result<SelfMotion<N>, AnalysisError>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let kinds = arm.joint_kinds();
    let all_revolute = kinds.iter().all(|&k| k == JointKind::Revolute);
    let span = options.prismatic_span();
    let betti = manifold_betti(arm, x0);
    let unreachable = || AnalysisError::Unreachable {
        target: x0.iter().copied().collect(),
        residual: None,
    };
    if R == 1 {
        let seeds = if N == 3 && M == 2 && all_revolute {
            torus_seeds(arm, x0, options.seed_grid)
        } else {
            manifold_samples(arm, x0, options.samples, span)
        };
        if seeds.is_empty() {
            return Err(unreachable());
        }
        let manifolds = components(arm, &seeds, x0, &TraceOptions::default())?;
        let points = critical_points(
            arm,
            x0,
            &manifolds,
            options.classification_rel_tol,
            &options.tolerances,
        )?;
        return Ok(SelfMotion {
            manifolds,
            mesh: None,
            points,
            betti,
            rounds: 1,
        });
    }
    // the mesh's box holds every prismatic extension that can reach x0
    let mesh = match manifold_mesh(arm, x0, options.mesh_grid, 2.0 * span + x0.norm()) {
        Ok(m) => Some(m),
        Err(AnalysisError::InvalidOption(_)) => None,
        Err(e) => return Err(e),
    };
    let vertex_seeds: Vec<SVector<f64, N>> = mesh.as_ref().map_or_else(Vec::new, |m| {
        m.critical_vertices()
            .iter()
            .map(|&v| m.configurations[v])
            .collect()
    });
    // two cell diagonals: a critical point lies within a cell of the surface's mesh
    let within = 2.0 * 3f64.sqrt() * std::f64::consts::TAU / options.mesh_grid as f64;
    let mut count = options.samples;
    let mut round = 0;
    let mut mirrors = Vec::new();
    // the points of the last round that passed the checks
    let mut passed: Option<usize> = None;
    loop {
        let mut seeds = vertex_seeds.clone();
        seeds.extend(mirrors.iter().copied());
        seeds.extend(manifold_samples(arm, x0, count, span));
        if seeds.is_empty() {
            return Err(unreachable());
        }
        let mut points = critical_points_from(
            arm,
            x0,
            &seeds,
            options.classification_rel_tol,
            &options.tolerances,
        )?;
        if let Some(m) = &mesh {
            for p in &mut points {
                p.component = m.component_of(&p.theta, within);
            }
        }
        let complete = mesh
            .as_ref()
            .is_none_or(|m| mismatched(m, &points).is_empty())
            && !fails_topology(&betti, &points, R);
        let settled = complete && passed == Some(points.len());
        if settled || round == MORE_SEEDS {
            return Ok(SelfMotion {
                manifolds: Vec::new(),
                mesh,
                points,
                betti,
                rounds: round + 1,
            });
        }
        if M == 2 {
            let arg = x0[1].atan2(x0[0]);
            mirrors = points
                .iter()
                .map(|p| mirror(&p.theta, &kinds, arg))
                .collect();
        }
        passed = complete.then_some(points.len());
        count *= 4;
        round += 1;
    }
}
