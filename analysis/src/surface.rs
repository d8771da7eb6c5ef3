//! The self-motion manifold of an r = 2 arm as a triangulated surface in the θ1-quotient,
//! for the Morse check of its critical points (Σ(−1)^index = χ) and for figures.
//!
//! With a revolute base, θ ↦ (θ2, θ3, θ4) maps the manifold {f(θ) = x} one-to-one onto
//! a level set in three coordinates: for a position task (n = 4) the tip of the arm with
//! θ1 = 0 must lie at distance |x| from the base, and θ1 is then the angle that turns it
//! onto x; for a pose task (n = 5, revolute last joint) φ fixes the last link, so the wrist
//! w = x − a_n(cos φ, sin φ) is known, the first four joints reach it the same way, and
//! θ5 restores φ. The level set is meshed by marching tetrahedra ([`SurfaceMesh`]), so χ
//! comes from the mesh alone, independently of the critical points.

use nalgebra::{SVector, Vector2};

use super::{AnalysisError, MeshAxis, MeshComponent, SurfaceMesh, wrap};
use nullspace_runtime::{JointKind, PlanarArm};

/// A meshed r = 2 self-motion manifold: vertices in (θ2, θ3, θ4), H at each.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, SVector, Task};
/// use nullspace_analysis::manifold_mesh;
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
/// let m = manifold_mesh(&arm, &SVector::from([2.0, 0.5]), 24, 4.0).unwrap();
/// assert!(m.components.iter().all(|c| c.closed));
/// assert_eq!(m.h.len(), m.mesh.vertices.len());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ManifoldMesh<const N: usize> {
    /// The box of (θ2, θ3, θ4): periodic for revolute joints, ±span for prismatic ones.
    pub axes: [MeshAxis; 3],
    /// The surface.
    pub mesh: SurfaceMesh,
    /// V, E, F and closedness of each connected component.
    pub components: Vec<MeshComponent>,
    /// The configuration on the manifold at every vertex (θ1, and θn of a pose task, solved).
    pub configurations: Vec<SVector<f64, N>>,
    /// H at every vertex.
    pub h: Vec<f64>,
    /// Whether a mesh 1.5 times finer has the same components with the same χ.
    pub resolved: bool,
}

impl<const N: usize> ManifoldMesh<N> {
    /// The component a configuration on the manifold lies on: that of the vertex nearest
    /// to its (θ2, θ3, θ4), if that vertex is within `within` (box units).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, SVector, Task};
    /// use nullspace_analysis::{manifold_mesh, manifold_samples};
    /// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
    /// let x = SVector::from([2.0, 0.5]);
    /// let m = manifold_mesh(&arm, &x, 24, 4.0).unwrap();
    /// let q = manifold_samples(&arm, &x, 1, 4.0)[0];
    /// assert!(m.component_of(&q, 0.5).is_some());
    /// assert!(m.component_of(&SVector::from([0.0, 0.0, 0.0, 0.0]), 0.01).is_none()); // stretched out: |x| = 4
    /// ```
    pub fn component_of(&self, q: &SVector<f64, N>, within: f64) -> Option<usize> {
        let p = [1, 2, 3].map(|k| {
            if self.axes[k - 1].periodic {
                wrap(q[k])
            } else {
                q[k]
            }
        });
        let v = self.mesh.nearest(&self.axes, p)?;
        let d: f64 = (0..3)
            .map(|k| {
                let x = self.mesh.vertices[v][k] - p[k];
                if self.axes[k].periodic { wrap(x) } else { x }
            })
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        (d <= within).then(|| self.mesh.component_of[v])
    }

    /// The vertices critical for H restricted to the mesh (Banchoff's piecewise-linear
    /// Morse theory): no higher neighbour (a maximum), no lower one (a minimum), or
    /// neighbours above in two or more arcs of the vertex's link (a saddle). Each lies
    /// near a critical point of H on the manifold, so Newton from them finds points
    /// that sampling misses.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, SVector, Task};
    /// use nullspace_analysis::manifold_mesh;
    /// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
    /// let m = manifold_mesh(&arm, &SVector::from([2.0, 0.5]), 24, 4.0).unwrap();
    /// let v = m.critical_vertices();
    /// let top = (0..m.h.len()).max_by(|&a, &b| m.h[a].total_cmp(&m.h[b])).unwrap();
    /// assert!(v.contains(&top));
    /// ```
    pub fn critical_vertices(&self) -> Vec<usize> {
        let mut around: Vec<Vec<(usize, usize)>> = vec![Vec::new(); self.h.len()];
        for t in &self.mesh.triangles {
            for k in 0..3 {
                around[t[k]].push((t[(k + 1) % 3], t[(k + 2) % 3]));
            }
        }
        // strict order with ties broken by index, so every vertex is above or below
        let above = |a: usize, b: usize| self.h[a].total_cmp(&self.h[b]).then(a.cmp(&b)).is_gt();
        (0..self.h.len())
            .filter(|&v| {
                let link = &around[v];
                let ups: Vec<usize> = {
                    let mut u: Vec<usize> = link
                        .iter()
                        .flat_map(|&(a, b)| [a, b])
                        .filter(|&w| above(w, v))
                        .collect();
                    u.sort_unstable();
                    u.dedup();
                    u
                };
                let degree = {
                    let mut all: Vec<usize> = link.iter().flat_map(|&(a, b)| [a, b]).collect();
                    all.sort_unstable();
                    all.dedup();
                    all.len()
                };
                if ups.is_empty() || ups.len() == degree {
                    return !link.is_empty();
                }
                // arcs of the upper link: components of `ups` joined by link edges
                let mut parent: Vec<usize> = (0..ups.len()).collect();
                let find = |parent: &mut Vec<usize>, mut i: usize| {
                    while parent[i] != i {
                        i = parent[i];
                    }
                    i
                };
                for &(a, b) in link {
                    if let (Ok(i), Ok(j)) = (ups.binary_search(&a), ups.binary_search(&b)) {
                        let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                        parent[ri.max(rj)] = ri.min(rj);
                    }
                }
                (0..ups.len())
                    .filter(|&i| find(&mut parent, i) == i)
                    .count()
                    >= 2
            })
            .collect()
    }
}

/// (x, y) of a vector's first two entries.
fn planar<const M: usize>(v: &SVector<f64, M>) -> Vector2<f64> {
    Vector2::new(v[0], v[1])
}

/// The point the first joints must reach, relative to the base, at q: the tip for a
/// position task, the wrist (tip less the last link, read off the last Jacobian column:
/// ∂p/∂θn is the link turned by 90°) for a pose task.
pub(crate) fn reach_point<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> Vector2<f64> {
    let p = planar(&arm.position(q));
    if M == 2 {
        return p;
    }
    let j = arm.jacobian(q);
    p - Vector2::new(j[(1, N - 1)], -j[(0, N - 1)])
}

/// The manifold of `x` meshed over `cells`³ cells of (θ2, θ3, θ4); prismatic coordinates
/// range over ±`span`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] unless r = 2 with a revolute base (and, for a pose
/// task, a revolute last joint) and 4 ≤ `cells` ≤ 256; [`AnalysisError::DegenerateTarget`]
/// when the point to reach is the base; [`AnalysisError::NonFinite`] for a non-finite `x`.
pub fn manifold_mesh<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    cells: usize,
    span: f64,
) -> Result<ManifoldMesh<N>, AnalysisError>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let kinds = arm.joint_kinds();
    if R != 2 || kinds[0] != JointKind::Revolute || (M == 3 && kinds[N - 1] != JointKind::Revolute)
    {
        return Err(AnalysisError::InvalidOption(
            "a manifold mesh needs r = 2, a revolute base and, for a pose task, a revolute last joint".into(),
        ));
    }
    if !(4..=256).contains(&cells) {
        return Err(AnalysisError::InvalidOption(format!(
            "a manifold mesh needs 4 ≤ cells ≤ 256, not {cells}"
        )));
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite { what: "target" });
    }
    let at = |c: [f64; 3]| {
        SVector::<f64, N>::from_fn(|i, _| if (1..=3).contains(&i) { c[i - 1] } else { 0.0 })
    };
    // the point the first four joints reach, in the world: x itself, or the wrist of φ
    let goal = if M == 2 {
        planar(x)
    } else {
        let zero = SVector::zeros();
        let link = planar(&arm.position(&zero)) - reach_point(arm, &zero);
        let turn = nalgebra::Rotation2::new(x[2] - arm.position(&zero)[2]);
        planar(x) - turn * link
    };
    let rho = goal.norm();
    if rho <= 1e-12 * (1.0 + planar(x).norm()) {
        return Err(AnalysisError::DegenerateTarget {
            target: x.iter().copied().collect(),
            reason: "the point the first joints reach is the base: a rotation about joint 1 leaves the manifold and H unchanged: give a target away from the base",
        });
    }
    let axes = [1, 2, 3].map(|k| match kinds[k] {
        JointKind::Revolute => MeshAxis::angle(),
        JointKind::Prismatic => MeshAxis::interval(-span, span),
    });
    let level = |c: [f64; 3]| reach_point(arm, &at(c)).norm() - rho;
    let mesh = SurfaceMesh::level_set(axes, cells, level);
    let components = mesh.components();
    let finer = SurfaceMesh::level_set(axes, cells * 3 / 2, level).components();
    let signature = |c: &[MeshComponent]| {
        let mut v: Vec<(i64, bool)> = c
            .iter()
            .map(|c| (c.euler_characteristic(), c.closed))
            .collect();
        v.sort_unstable();
        v
    };
    let resolved = signature(&components) == signature(&finer);
    let configurations: Vec<SVector<f64, N>> = mesh
        .vertices
        .iter()
        .map(|&c| {
            let mut q = at(c);
            let p = reach_point(arm, &q);
            q[0] = wrap(goal.y.atan2(goal.x) - p.y.atan2(p.x));
            if M == 3 {
                q[N - 1] = wrap(x[2] - arm.position(&q)[2]);
            }
            q
        })
        .collect();
    let h = configurations.iter().map(|q| arm.criterion(q)).collect();
    Ok(ManifoldMesh {
        axes,
        components,
        mesh,
        configurations,
        h,
        resolved,
    })
}
