//! Triangulated level surfaces {s = 0} of a function on a 3-D box whose axes may be
//! periodic (marching tetrahedra on the Kuhn triangulation of a grid), and the Euler
//! characteristic V − E + F of each connected component. The grid's sign pattern alone
//! fixes the triangles, so the mesh is a closed 2-manifold wherever the surface does not
//! reach a non-periodic face: χ is exact for the mesh, and equals the surface's once the
//! grid resolves its handles.

use std::collections::{HashMap, HashSet};

/// One axis of the box: [lo, hi), periodic or not.
///
/// # Example
/// ```
/// use nullspace_analysis::MeshAxis;
/// let a = MeshAxis::angle();
/// assert!(a.periodic && (a.hi - a.lo - std::f64::consts::TAU).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshAxis {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Whether hi is identified with lo (a revolute joint).
    pub periodic: bool,
}

impl MeshAxis {
    /// A revolute coordinate, (−π, π] with its ends identified.
    pub fn angle() -> Self {
        Self {
            lo: -std::f64::consts::PI,
            hi: std::f64::consts::PI,
            periodic: true,
        }
    }

    /// A bounded coordinate [lo, hi].
    pub fn interval(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            periodic: false,
        }
    }

    /// Grid points along the axis for `cells` cells.
    fn points(&self, cells: usize) -> usize {
        if self.periodic { cells } else { cells + 1 }
    }
}

/// A connected piece of a [`SurfaceMesh`] and its counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MeshComponent {
    /// V.
    pub vertices: usize,
    /// E.
    pub edges: usize,
    /// F.
    pub faces: usize,
    /// Every edge borders two triangles: no boundary (the surface stays inside the box).
    pub closed: bool,
}

impl MeshComponent {
    /// χ = V − E + F.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
    }
}

/// A triangulated surface: vertices in box coordinates (periodic ones wrapped into
/// [lo, hi)), triangles by vertex index, and the component of every vertex.
///
/// # Example
/// ```
/// use nullspace_analysis::{MeshAxis, SurfaceMesh};
/// // The unit sphere in a box: one closed component with χ = 2.
/// let b = MeshAxis::interval(-2.0, 2.0);
/// let m = SurfaceMesh::level_set([b; 3], 16, |p| p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0);
/// let c = m.components();
/// assert_eq!(c.len(), 1);
/// assert!(c[0].closed);
/// assert_eq!(c[0].euler_characteristic(), 2);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SurfaceMesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles.
    pub triangles: Vec<[usize; 3]>,
    /// The component (index into [`SurfaceMesh::components`]) of each vertex.
    pub component_of: Vec<usize>,
}

/// The six tetrahedra of a cube along its main diagonal (corner bits: x = 1, y = 2,
/// z = 4): 0 → e_a → e_a + e_b → 7 for each order (a, b, c) of the axes. The same split in
/// every cube, so neighbouring cubes share face diagonals and the mesh is conforming.
const KUHN: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

impl SurfaceMesh {
    /// The surface s = 0 over `cells`³ cells of the box (s evaluated in parallel at the
    /// grid points; s < 0 counts as inside, so an exact zero never splits a vertex).
    pub fn level_set<F>(axes: [MeshAxis; 3], cells: usize, s: F) -> Self
    where
        F: Fn([f64; 3]) -> f64 + Sync,
    {
        let cells = cells.max(2);
        let dims = axes.map(|a| a.points(cells));
        let step = axes.map(|a| (a.hi - a.lo) / cells as f64);
        let coord = |k: usize, i: usize| axes[k].lo + step[k] * i as f64;
        let total = dims[0] * dims[1] * dims[2];
        let values: Vec<f64> = nullspace_runtime::parallel::map(total, |l| {
            let (i, j, k) = (l % dims[0], l / dims[0] % dims[1], l / (dims[0] * dims[1]));
            s([coord(0, i), coord(1, j), coord(2, k)])
        });
        // grid point (unwrapped integer coordinates) → linear index
        let index = |p: [usize; 3]| {
            let w = [p[0] % dims[0], p[1] % dims[1], p[2] % dims[2]];
            w[0] + dims[0] * (w[1] + dims[1] * w[2])
        };
        let mut mesh = Self::default();
        let mut on_edge: HashMap<(usize, usize), usize> = HashMap::new();
        let mut vertex = |a: [usize; 3], b: [usize; 3], mesh: &mut Self| {
            let (ia, ib) = (index(a), index(b));
            let key = (ia.min(ib), ia.max(ib));
            *on_edge.entry(key).or_insert_with(|| {
                let (va, vb) = (values[ia], values[ib]);
                let t = va / (va - vb);
                let p = [0, 1, 2].map(|k| {
                    let x = coord(k, a[k]) + t * (coord(k, b[k]) - coord(k, a[k]));
                    let ax = axes[k];
                    if ax.periodic {
                        ax.lo + (x - ax.lo).rem_euclid(ax.hi - ax.lo)
                    } else {
                        x
                    }
                });
                mesh.vertices.push(p);
                mesh.vertices.len() - 1
            })
        };
        for k in 0..cells {
            for j in 0..cells {
                for i in 0..cells {
                    let corner = |c: usize| [i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)];
                    for tet in KUHN {
                        let p = tet.map(corner);
                        let inside: Vec<usize> =
                            (0..4).filter(|&v| values[index(p[v])] < 0.0).collect();
                        let outside: Vec<usize> = (0..4).filter(|v| !inside.contains(v)).collect();
                        let mut e = |a: usize, b: usize| vertex(p[a], p[b], &mut mesh);
                        match (inside.as_slice(), outside.as_slice()) {
                            ([v], o) | (o, [v]) if o.len() == 3 => {
                                let t = [e(*v, o[0]), e(*v, o[1]), e(*v, o[2])];
                                mesh.triangles.push(t);
                            }
                            (&[a, b], &[c, d]) => {
                                let (ac, ad, bd, bc) = (e(a, c), e(a, d), e(b, d), e(b, c));
                                mesh.triangles.push([ac, ad, bd]);
                                mesh.triangles.push([ac, bd, bc]);
                            }
                            _ => {}
                        }
                    }
                }
            }
        }
        mesh.component_of = mesh.label_components();
        mesh
    }

    /// Union–find over the triangles' vertices.
    fn label_components(&self) -> Vec<usize> {
        let mut parent: Vec<usize> = (0..self.vertices.len()).collect();
        fn root(parent: &mut [usize], mut v: usize) -> usize {
            while parent[v] != v {
                parent[v] = parent[parent[v]];
                v = parent[v];
            }
            v
        }
        for t in &self.triangles {
            for w in [t[1], t[2]] {
                let (a, b) = (root(&mut parent, t[0]), root(&mut parent, w));
                parent[a.max(b)] = a.min(b);
            }
        }
        let mut label = HashMap::new();
        (0..self.vertices.len())
            .map(|v| {
                let r = root(&mut parent, v);
                let next = label.len();
                *label.entry(r).or_insert(next)
            })
            .collect()
    }

    /// V, E, F and closedness of each component.
    pub fn components(&self) -> Vec<MeshComponent> {
        let count = self.component_of.iter().max().map_or(0, |&c| c + 1);
        let mut out = vec![
            MeshComponent {
                vertices: 0,
                edges: 0,
                faces: 0,
                closed: true,
            };
            count
        ];
        for &c in &self.component_of {
            out[c].vertices += 1;
        }
        let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
        for t in &self.triangles {
            out[self.component_of[t[0]]].faces += 1;
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        for (&(a, _), &uses) in &edges {
            let c = &mut out[self.component_of[a]];
            c.edges += 1;
            c.closed &= uses == 2;
        }
        out
    }

    /// The vertex nearest to `p` (periodic axes measured modulo their length), if any.
    pub fn nearest(&self, axes: &[MeshAxis; 3], p: [f64; 3]) -> Option<usize> {
        let d = |v: &[f64; 3]| {
            (0..3)
                .map(|k| {
                    let mut x = (v[k] - p[k]).abs();
                    if axes[k].periodic {
                        let len = axes[k].hi - axes[k].lo;
                        x = x.rem_euclid(len);
                        x = x.min(len - x);
                    }
                    x * x
                })
                .sum::<f64>()
        };
        (0..self.vertices.len())
            .min_by(|&a, &b| d(&self.vertices[a]).total_cmp(&d(&self.vertices[b])))
    }

    /// Unique edges, for callers drawing the mesh.
    pub fn edges(&self) -> Vec<(usize, usize)> {
        let mut set = HashSet::new();
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                set.insert((a.min(b), a.max(b)));
            }
        }
        let mut v: Vec<_> = set.into_iter().collect();
        v.sort_unstable();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chi(m: &SurfaceMesh) -> Vec<(i64, bool)> {
        let mut v: Vec<_> = m
            .components()
            .iter()
            .map(|c| (c.euler_characteristic(), c.closed))
            .collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn periodic_surfaces_have_their_euler_characteristics() {
        let t = MeshAxis::angle();
        // cos z = 0.3: two flat tori in T³
        let m = SurfaceMesh::level_set([t; 3], 12, |p| p[2].cos() - 0.3);
        assert_eq!(chi(&m), [(0, true), (0, true)]);
        // a tube around the x-circle: one torus
        let m = SurfaceMesh::level_set([t; 3], 24, |p| p[1] * p[1] + p[2] * p[2] - 1.0);
        assert_eq!(chi(&m), [(0, true)]);
        // a ball in the torus: a sphere
        let m = SurfaceMesh::level_set([t; 3], 24, |p| p.iter().map(|x| x * x).sum::<f64>() - 1.0);
        assert_eq!(chi(&m), [(2, true)]);
        // cos x + cos y + cos z = 0 (Schwarz P): genus 3 in T³, χ = −4
        let m = SurfaceMesh::level_set([t; 3], 32, |p| p.iter().map(|x| x.cos()).sum::<f64>());
        assert_eq!(chi(&m), [(-4, true)]);
    }

    #[test]
    fn a_surface_through_a_bounded_face_is_open() {
        let b = MeshAxis::interval(-1.0, 1.0);
        let m = SurfaceMesh::level_set([b; 3], 8, |p| p[2] - 0.1);
        assert_eq!(chi(&m), [(1, false)]); // a disc
        assert!(
            SurfaceMesh::level_set([b; 3], 8, |_| 1.0)
                .components()
                .is_empty()
        );
    }

    #[test]
    fn nearest_wraps_periodic_axes() {
        let t = MeshAxis::angle();
        // sheets at x = 2.9 ± 0.141; from x = −3, the nearer one is across the seam
        let m = SurfaceMesh::level_set([t; 3], 64, |p| (p[0] - 2.9).cos() - 0.99);
        let v = m.nearest(&[t; 3], [-3.0, 0.0, 0.0]).unwrap();
        let far = 2.9 + 0.99f64.acos();
        assert!((m.vertices[v][0] - far).abs() < 0.02, "{:?}", m.vertices[v]);
    }
}
