//! The analysis of Sections III–IV: self-motion manifolds, critical points of H
//! on them, maps of the θ2–θ3 torus (SFS, MCL, inflection curves), tracking with
//! the extended Jacobian and gradient projection, and the two-stage method.
//!
//! Everything is generic over [`PlanarArm`](crate::PlanarArm), so it runs on
//! generated solvers and on the reference alike.

mod critical;
mod dopri;
mod error;
mod manifold;
mod maps;
mod mesh;
mod newton;
mod quotient;
mod report;
mod samples;
mod self_motion;
mod study;
mod summary;
mod surface;
mod topology;
mod track;
mod trajectory;
mod workspace;

pub use crate::step::extended_jacobian_velocity;
pub use critical::{
    CriticalPoint, critical_points, critical_points_from, index_counts, refine_critical_point,
};
pub use error::AnalysisError;
pub use manifold::{Manifold, TraceOptions, TraceStop, components, torus_seeds, trace};
pub use maps::{Curve, MAX_GRID, MapOptions, Slice, TorusMap, algorithmic_singular_points};
pub use mesh::{MeshAxis, MeshComponent, SurfaceMesh};
pub use newton::{NewtonOptions, project};
pub use quotient::{
    AlgorithmicPoint, AlgorithmicSearch, SearchRecord, SfsEstimate, algorithmic_points,
    sfs_fraction,
};
pub use report::closed_in_words;
pub use samples::manifold_samples;
pub use self_motion::{SelfMotion, self_motion};
pub use study::{HeldPath, Stage, Starts, Study, StudyOptions, StudyPath, StudyRun, wrapped};
pub use summary::{
    ArmDims, ComponentSummary, DesignSummary, Meta, PointSummary, RunSummary, StudySummary,
};
pub use surface::{ManifoldMesh, manifold_mesh};
pub use topology::{
    GENERIC_TOLERANCE, NoBetti, TopologyCheck, euler_characteristic, is_generic, manifold_betti,
    morse_check, polygon_betti,
};
pub use track::{Method, MethodKind, Outcome, Sample, TrackOptions, Tracking, track};
pub use trajectory::{Circle, FnTrajectory, Line, Trajectory};
pub use workspace::{InvertibleWorkspace, RadialStop, invertible_workspace, two_stage};

/// Wraps an angle to (−π, π].
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::wrap;
/// assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// Distance between configurations on the torus: revolute coordinates modulo 2π.
pub(crate) fn torus_distance<const N: usize>(
    revolute: &[bool; N],
    a: &nalgebra::SVector<f64, N>,
    b: &nalgebra::SVector<f64, N>,
) -> f64 {
    (0..N)
        .map(|k| {
            let d = a[k] - b[k];
            if revolute[k] { wrap(d) } else { d }
        })
        .map(|d| d * d)
        .sum::<f64>()
        .sqrt()
}
