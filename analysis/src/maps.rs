//! Maps on a 2-D slice of the configuration torus (θ2–θ3 for n = 3): the SFS of
//! Eq. 12, the MCL (g = 0), inflection curves (ZᵀBZ = 0), kinematic singularities
//! and self-motion manifolds, with contours from the `contour` crate (marching squares).

use std::f64::consts::{PI, TAU};

use nalgebra::{SMatrix, SVector};

use super::{AnalysisError, NewtonStep, NewtonSteps, damped_newton, wrap};
use nullspace_runtime::{NullBasis, Optimality, PlanarArm, linalg, minors};

/// Blocks of four cells per parallel task: 256 cells, enough to outweigh the scheduling.
const GROUPS: usize = 64;

/// Which two joints a map varies, and the values of the others.
///
/// # Example
/// ```
/// use nullspace_analysis::Slice;
/// let s = Slice::<3>::theta23().unwrap();
/// assert_eq!(s.at(0.5, -0.5), nullspace_runtime::SVector::from([0.0, 0.5, -0.5]));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slice<const N: usize> {
    /// The configuration the other joints are held at.
    pub base: SVector<f64, N>,
    /// The two joints varied over (−π, π].
    pub axes: (usize, usize),
}

impl<const N: usize> Slice<N> {
    /// The θ2–θ3 torus of a 3-joint arm (θ1 = 0: nothing here depends on θ1).
    ///
    /// # Errors
    /// [`AnalysisError::NeedsSlice`] unless N = 3.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::{AnalysisError, Slice};
    /// assert_eq!(Slice::<3>::theta23().unwrap().axes, (1, 2));
    /// assert_eq!(Slice::<4>::theta23(), Err(AnalysisError::NeedsSlice { n: 4 }));
    /// ```
    pub fn theta23() -> Result<Self, AnalysisError> {
        if N != 3 {
            return Err(AnalysisError::NeedsSlice { n: N });
        }
        Ok(Self {
            base: SVector::zeros(),
            axes: (1, 2),
        })
    }

    /// The configuration at slice coordinates (a, b).
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::Slice;
    /// let s = Slice::<4> { base: [0.1, 0.0, 0.0, 0.2].into(), axes: (1, 2) };
    /// assert_eq!(s.at(1.0, 2.0), nullspace_runtime::SVector::from([0.1, 1.0, 2.0, 0.2]));
    /// ```
    pub fn at(&self, a: f64, b: f64) -> SVector<f64, N> {
        let mut q = self.base;
        q[self.axes.0] = a;
        q[self.axes.1] = b;
        q
    }
}

/// The sides a map's grid may have, the one range every caller checks (the study, the
/// command line, Python): from 8 (coarser shows nothing) to 4096, 1.7e7 cells, whose maps
/// take about 1 GB.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{GRID_SIDES, MapOptions, Slice, TorusMap};
/// let opts = MapOptions { grid: GRID_SIDES.end() + 1, ..MapOptions::default() };
/// assert!(TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &opts).is_err());
/// ```
pub const GRID_SIDES: core::ops::RangeInclusive<usize> = 8..=4096;

/// Grid size and the scale-free kinematic threshold of a map.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MapOptions, Slice, TorusMap};
/// // A coarser kinematic threshold leaves more cells undefined (NaN) around the singular curves.
/// let undefined = |kinematic| {
///     let o = MapOptions { grid: 32, kinematic };
///     let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &o).unwrap();
///     map.g.iter().filter(|g| g.is_nan()).count()
/// };
/// assert!(undefined(0.2) > undefined(MapOptions::default().kinematic));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapOptions {
    /// Cells per axis; the cells' centres sit half a cell off the axes' zeros.
    pub grid: usize,
    /// H/‖J‖^m below this counts as a kinematic singularity.
    pub kinematic: f64,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            grid: 256,
            kinematic: 1e-9,
        }
    }
}

/// A polyline on the slice, in slice coordinates (radians), split where it crosses the seam.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MapOptions, Slice, TorusMap};
/// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 48, ..MapOptions::default() }).unwrap();
/// let curves = map.manifold(2.0);
/// assert!(curves.iter().all(|c| c.points.len() >= 2));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curve {
    /// (θ_a, θ_b) vertices.
    pub points: Vec<(f64, f64)>,
}

/// Values on a grid of the slice, row-major with θ_a fastest.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MapOptions, Slice, TorusMap};
/// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 32, ..MapOptions::default() }).unwrap();
/// assert_eq!((map.det.len(), map.axis.len()), (32 * 32, 32));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TorusMap<const N: usize> {
    /// The slice mapped.
    pub slice: Slice<N>,
    /// Cells per axis.
    pub grid: usize,
    /// The H/‖J‖^m threshold it was computed with ([`MapOptions::kinematic`]).
    pub kinematic: f64,
    /// Cell centres along each axis.
    pub axis: Vec<f64>,
    /// D = det(J Jᵀ).
    pub det: Vec<f64>,
    /// g with unit Z (NaN at kinematic singularities).
    pub g: Vec<f64>,
    /// The largest eigenvalue of ZᵀBZ (unit Z): negative inside the SFS (NaN at singularities).
    pub max_eigenvalue: Vec<f64>,
    /// |f(θ)| (of the position rows): its level sets are the self-motion manifolds of
    /// position tasks for n = 3, their traces on the slice for n > 3.
    pub radius: Vec<f64>,
    /// The arm's redundancy r: g = 0 is a curve on a slice only for r = 1 (r rows vanish
    /// on a set of dimension 2 − r), so [`TorusMap::mcl`] is empty for r > 1.
    pub redundancy: usize,
}

impl<const N: usize> TorusMap<N> {
    /// Evaluates the map, bands of cells in parallel.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for a grid outside [`GRID_SIDES`] or axes out of range
    /// or equal; [`AnalysisError::NonFinite`] for a non-finite base.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm};
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 32, ..Default::default() }).unwrap();
    /// assert!(map.sfs_fraction() > 0.0 && map.sfs_fraction() < 1.0);
    /// ```
    pub fn compute<const M: usize, const R: usize, A: PlanarArm<N, M, R> + Sync>(
        arm: &A,
        slice: Slice<N>,
        opts: &MapOptions,
    ) -> Result<Self, AnalysisError> {
        let (a, b) = slice.axes;
        if !GRID_SIDES.contains(&opts.grid) || a >= N || b >= N || a == b {
            return Err(AnalysisError::InvalidOption(format!(
                "a map needs a grid in {GRID_SIDES:?} and two distinct joints below {N}: grid {}, axes {:?}",
                opts.grid, slice.axes
            )));
        }
        if slice.base.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite { what: "slice base" });
        }
        let n = opts.grid;
        let step = TAU / n as f64;
        let axis: Vec<f64> = (0..n).map(|i| -PI + step * (i as f64 + 0.5)).collect();
        // four cells per generated call (the lanes of one block), the last group padded,
        // written in place into the four columns
        let cells = n * n;
        let (mut det, mut g, mut max_eigenvalue, mut radius) = (
            vec![0.0; cells],
            vec![0.0; cells],
            vec![0.0; cells],
            vec![0.0; cells],
        );
        // bands of GROUPS blocks on rayon's threads, each block written in place after
        let groups = cells.div_ceil(4);
        let bands = groups.div_ceil(GROUPS);
        let computed = crate::interrupt::map(bands, |band| {
            (band * GROUPS..((band + 1) * GROUPS).min(groups))
                .map(|group| {
                    let ks: [usize; 4] = core::array::from_fn(|i| (4 * group + i).min(cells - 1));
                    let qs = ks.map(|k| slice.at(axis[k % n], axis[k / n]));
                    let values: [[f64; 4]; 4] = if R == 1 {
                        arm.map_cells4(&qs).map(|cell| {
                            let (dj, h) = (cell.det_jjt, cell.det_jjt.sqrt());
                            // the adjugate null vector has length H: unit-Z values by scaling
                            map_values(dj, &cell.jacobian, &cell.position, opts.kinematic, || {
                                (
                                    cell.optimality_constraint[0] / h,
                                    cell.adjugate_reduced_hessian[(0, 0)] / dj,
                                )
                            })
                        })
                    } else {
                        // the unit basis needs the whole evaluation, which has D, J and f too
                        qs.map(|q| {
                            let e = arm.evaluate(&q);
                            map_values(e.det_jjt, &e.jacobian, &e.position, opts.kinematic, || {
                                let o = Optimality::new(&e, NullBasis::Unit);
                                (o.g[0], o.principal_curvatures()[R - 1])
                            })
                        })
                    };
                    values
                })
                .collect::<Vec<[[f64; 4]; 4]>>()
        })?;
        for (group, values) in computed.iter().flatten().enumerate() {
            for (i, v) in values.iter().enumerate() {
                let k = 4 * group + i;
                if k < cells {
                    [det[k], g[k], max_eigenvalue[k], radius[k]] = *v;
                }
            }
        }
        Ok(Self {
            slice,
            grid: n,
            kinematic: opts.kinematic,
            det,
            g,
            max_eigenvalue,
            radius,
            redundancy: R,
            axis,
        })
    }

    /// Bytes a map of `grid` × `grid` cells needs at its peak: its four columns, the
    /// cells computed before they are written in place, and a contour's padded copy
    /// (measured: see docs/performance.md).
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::TorusMap;
    /// assert_eq!(TorusMap::<3>::bytes(256), 256 * 256 * 72);
    /// ```
    pub fn bytes(grid: usize) -> u64 {
        const PER_CELL: u64 = 4 * 8 + 4 * 8 + 8;
        (grid as u64).saturating_pow(2).saturating_mul(PER_CELL)
    }

    /// The fraction of the slice inside the SFS (ZᵀBZ negative definite, Eq. 12).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 64, ..MapOptions::default() }).unwrap();
    /// assert!((map.sfs_fraction() - 0.575).abs() < 0.02); // 0.5749 at 256²
    /// ```
    pub fn sfs_fraction(&self) -> f64 {
        self.max_eigenvalue.iter().filter(|&&c| c < 0.0).count() as f64
            / self.max_eigenvalue.len() as f64
    }

    /// The MCL, g = 0 (Eq. 7).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 48, ..MapOptions::default() }).unwrap();
    /// assert!(!map.mcl().is_empty());
    /// ```
    pub fn mcl(&self) -> Vec<Curve> {
        if self.redundancy > 1 {
            return Vec::new();
        }
        self.contour(&self.g, 0.0)
    }

    /// The inflection curves, ZᵀBZ = 0: the boundary of the SFS.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 48, ..MapOptions::default() }).unwrap();
    /// assert!(!map.inflection().is_empty()); // the SFS has a boundary
    /// ```
    pub fn inflection(&self) -> Vec<Curve> {
        self.contour(&self.max_eigenvalue, 0.0)
    }

    /// The level set |f| = ρ: for n = 3 position arms, the self-motion manifolds of every target at distance ρ.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 48, ..MapOptions::default() }).unwrap();
    /// assert!(map.manifold(8.0).is_empty()); // beyond the reach of 7.5
    /// ```
    pub fn manifold(&self, rho: f64) -> Vec<Curve> {
        self.contour(&self.radius, rho)
    }

    /// Grid cells that are local minima of D with H/‖J‖^m small: the kinematic singular points, to grid accuracy.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MapOptions, Slice, TorusMap};
    /// // An odd grid has a cell centred on θ2 = θ3 = 0, the stretched-out arm.
    /// let map = TorusMap::compute(&DhArm::paper(), Slice::theta23().unwrap(), &MapOptions { grid: 63, ..MapOptions::default() }).unwrap();
    /// let points = map.kinematic_singular_points();
    /// assert!(points.contains(&(0.0, 0.0)));
    /// // Every one is near θ2, θ3 ∈ {0, π} (the 3R arm's singular configurations).
    /// let near = |v: f64| v.abs() < 0.1 || (v.abs() - std::f64::consts::PI).abs() < 0.1;
    /// assert!(points.iter().all(|&(a, b)| near(a) && near(b)));
    /// ```
    pub fn kinematic_singular_points(&self) -> Vec<(f64, f64)> {
        let n = self.grid;
        let at = |i: usize, j: usize| self.det[(j % n) * n + (i % n)];
        let max = self.det.iter().copied().fold(0.0, f64::max);
        let mut out = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let d = at(i, j);
                let neighbours = [(i + n - 1, j), (i + 1, j), (i, j + n - 1), (i, j + 1)];
                if d < 1e-3 * max && neighbours.iter().all(|&(a, b)| d <= at(a, b)) {
                    out.push((self.axis[i], self.axis[j]));
                }
            }
        }
        out
    }

    /// Isolines of `values` at `level` on the torus: the grid is extended by its
    /// periodic copy so curves continue across the seam, then split where they touch
    /// the border (the crate closes rings along it).
    fn contour(&self, values: &[f64], level: f64) -> Vec<Curve> {
        let n = self.grid;
        let m = n + 1;
        let padded: Vec<f64> = (0..m * m)
            .map(|k| {
                let v = values[(k / m % n) * n + (k % m % n)];
                if v.is_nan() { f64::NEG_INFINITY } else { v }
            })
            .collect();
        let Ok(lines) = contour::ContourBuilder::new(m, m, true).lines(&padded, &[level]) else {
            return Vec::new();
        };
        let step = TAU / n as f64;
        let to_angle = |v: f64| -PI + step * v;
        // a contour point beside an undefined cell (NaN: a kinematic singularity, or a
        // criterion undefined beyond a joint limit) bounds that region, not the level set
        let undefined = |px: f64, py: f64| {
            let (x0, y0) = (px.floor().max(0.0) as usize, py.floor().max(0.0) as usize);
            [(x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1)]
                .iter()
                .any(|&(x, y)| x < m && y < m && padded[y * m + x] == f64::NEG_INFINITY)
        };
        let border = |x: f64| x <= 0.5 || x >= m as f64 - 0.5;
        let mut curves = Vec::new();
        for line in lines {
            for ring in line.geometry().0.iter() {
                let mut current = Curve::default();
                for p in ring.0.iter() {
                    if border(p.x) || border(p.y) || undefined(p.x, p.y) {
                        if current.points.len() > 1 {
                            curves.push(std::mem::take(&mut current));
                        }
                        current.points.clear();
                        continue;
                    }
                    current.points.push((to_angle(p.x), to_angle(p.y)));
                }
                if current.points.len() > 1 {
                    curves.push(current);
                }
            }
        }
        curves
    }
}

/// (g, largest eigenvalue of ZᵀBZ) at slice point (a, b).
/// D, g and the largest eigenvalue of ZᵀBZ for the unit basis (from `unit`, NaN inside
/// the kinematic band), and |f| of the position rows, of one cell.
fn map_values<const N: usize, const M: usize>(
    d: f64,
    jacobian: &SMatrix<f64, M, N>,
    position: &SVector<f64, M>,
    kinematic: f64,
    unit: impl FnOnce() -> (f64, f64),
) -> [f64; 4] {
    let (g, c) = if minors::in_kinematic_band(d, jacobian, kinematic) {
        (f64::NAN, f64::NAN)
    } else {
        unit()
    };
    [d, g, c, position.fixed_view::<2, 1>(0, 0).norm()]
}

fn mcl_and_inflection<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    slice: &Slice<N>,
    a: f64,
    b: f64,
) -> SVector<f64, 2> {
    let o = Optimality::new(&arm.evaluate(&slice.at(a, b)), NullBasis::Unit);
    SVector::from([o.g[0], o.principal_curvatures()[R - 1]])
}

/// The algorithmic singular points of the slice (Eqs. 13–14): where the MCL meets an
/// inflection curve. Seeds come from crossings of the two contours; each is refined by
/// Newton on (g, ZᵀBZ) = 0 in slice coordinates, so the result is not read off the grid.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MapOptions, Slice, TorusMap, algorithmic_singular_points};
/// let arm = DhArm::paper();
/// let map = TorusMap::compute(&arm, Slice::theta23().unwrap(), &MapOptions { grid: 128, ..MapOptions::default() }).unwrap();
/// assert_eq!(algorithmic_singular_points(&arm, &map).len(), 10);
/// ```
pub fn algorithmic_singular_points<
    const N: usize,
    const M: usize,
    const R: usize,
    A: PlanarArm<N, M, R>,
>(
    arm: &A,
    map: &TorusMap<N>,
) -> Vec<(f64, f64)> {
    let mut seeds = Vec::new();
    let (mcl, infl) = (map.mcl(), map.inflection());
    for c in &mcl {
        for d in &infl {
            for s in c.points.windows(2) {
                for t in d.points.windows(2) {
                    if let Some(p) = segment_intersection(s[0], s[1], t[0], t[1]) {
                        seeds.push(p);
                    }
                }
            }
        }
    }
    let mut out: Vec<(f64, f64)> = Vec::new();
    // plain Newton (the seeds are on both curves' polylines already)
    let steps = NewtonSteps {
        max_iterations: 30,
        max_step: f64::INFINITY,
        step_tolerance: 1e-12,
        relative: false,
    };
    for (a0, b0) in seeds {
        // the residual and the Jacobian's size at the last step, for the final test
        let mut last = (f64::INFINITY, 0.0);
        let root = damped_newton(SVector::from([a0, b0]), &steps, |p| {
            let (a, b) = (p[0], p[1]);
            let r = mcl_and_inflection(arm, &map.slice, a, b);
            let h = 1e-6;
            let ja = (mcl_and_inflection(arm, &map.slice, a + h, b)
                - mcl_and_inflection(arm, &map.slice, a - h, b))
                / (2.0 * h);
            let jb = (mcl_and_inflection(arm, &map.slice, a, b + h)
                - mcl_and_inflection(arm, &map.slice, a, b - h))
                / (2.0 * h);
            let jac = SMatrix::<f64, 2, 2>::from_columns(&[ja, jb]);
            last = (r.norm(), jac.norm());
            linalg::solve(&jac, &(-r)).map(NewtonStep::Step)
        });
        let Ok(p) = root else { continue };
        let ok = last.0 < 1e-8 * (1.0 + last.1);
        let (a, b) = (wrap(p[0]), wrap(p[1]));
        if ok
            && !out
                .iter()
                .any(|&(x, y)| wrap(x - a).hypot(wrap(y - b)) < 1e-6)
        {
            out.push((a, b));
        }
    }
    out.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    out
}

fn segment_intersection(
    p1: (f64, f64),
    p2: (f64, f64),
    q1: (f64, f64),
    q2: (f64, f64),
) -> Option<(f64, f64)> {
    let r = (p2.0 - p1.0, p2.1 - p1.1);
    let s = (q2.0 - q1.0, q2.1 - q1.1);
    let den = r.0 * s.1 - r.1 * s.0;
    if den == 0.0 {
        return None;
    }
    let w = (q1.0 - p1.0, q1.1 - p1.1);
    let t = (w.0 * s.1 - w.1 * s.0) / den;
    let u = (w.0 * r.1 - w.1 * r.0) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u))
        .then_some((p1.0 + t * r.0, p1.1 + t * r.1))
}
