//! The analysis of Sections III–IV: self-motion manifolds, critical points of H
//! on them, maps of the θ2–θ3 torus (SFS, MCL, inflection curves), tracking with
//! the extended Jacobian and gradient projection, and the two-stage method.
//!
//! Everything is generic over [`PlanarArm`](nullspace_runtime::PlanarArm), so it runs on
//! generated solvers and on the reference alike. Equation numbers in the docs are the
//! paper's (*On the Singularities of Optimality Constraint-based Resolved Motion Methods
//! for a Redundant Manipulator*); `docs/theory.md` maps each to the item implementing it.
//! Figures of a study are the `nullspace-plot` crate.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod brackets;
mod certify;
mod critical;
mod curves;
mod dopri;
mod error;
mod hidden;
pub mod interrupt;
mod limit;
mod manifold;
mod maps;
mod mesh;
mod newton;
mod options;
mod quotient;
mod report;
mod samples;
mod self_motion;
mod study;
mod summary;
mod surface;
mod topology;
mod torus;
mod track;
mod trajectory;
mod workspace;

pub use certify::{
    CertifiedBox, CertifyOptions, Matched, StudyCertificate, SystemCertificate, certifiable,
    certify_algorithmic_points, certify_critical_points,
};
pub use critical::{
    CriticalPoint, critical_points, critical_points_from, index_counts, refine_critical_point,
};
pub use curves::{AlgorithmicCurve, CurveEnd, CurveOptions, CurveSearch};
pub use error::AnalysisError;
pub use limit::Partial;
pub use manifold::{Manifold, TraceOptions, TraceStop, components, torus_seeds, trace};
pub use maps::{Curve, GRID_SIDES, MapOptions, Slice, TorusMap, algorithmic_singular_points};
pub use mesh::{MeshAxis, MeshComponent, SurfaceMesh};
pub use newton::{NewtonOptions, NewtonStep, NewtonSteps, NoConvergence, damped_newton, project};
pub use nullspace_runtime::extended_jacobian_velocity;
pub use options::{HeldPath, Starts, StudyOptions, StudyPath, map_slice};
pub use quotient::{
    AlgorithmicPoint, AlgorithmicSearch, SearchRecord, SfsEstimate, algorithmic_points,
    sfs_fraction,
};
pub use report::closed_in_words;
pub use samples::manifold_samples;
pub use self_motion::{SelfMotion, self_motion};
pub use study::{Stage, Study, StudyRun};
pub use summary::{
    ArmDims, ComponentSummary, CurveSummary, DesignSummary, Meta, PointSummary, RunSummary,
    StudySummary,
};
pub use surface::{ManifoldMesh, manifold_mesh};
pub use topology::{
    GENERIC_TOLERANCE, NoBetti, TopologyCheck, euler_characteristic, is_generic, manifold_betti,
    morse_check, polygon_betti,
};
pub use torus::{Torus, halton, wrap, wrapped};
pub use track::{Method, MethodKind, Outcome, Sample, TrackOptions, Tracking, track};
pub use trajectory::{Circle, FnTrajectory, Line, Trajectory};
pub use workspace::{InvertibleWorkspace, RadialStop, invertible_workspace, two_stage};
