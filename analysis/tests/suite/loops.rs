//! r = 1: the critical points read off traced loops do not depend on the trace's step,
//! from 0.005 to 0.2 (four times the default's largest), on targets where a maximum and a
//! minimum lie within one step and g does not change sign between the trace points.

use nalgebra::SVector;
use nullspace_analysis::{
    CriticalPoint, Torus, TraceOptions, components, critical_points, manifold_samples,
};
use nullspace_runtime::{DhArm, Joint, PlanarArm, Task, Tolerances};

fn points_at_step<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    step: f64,
) -> Vec<CriticalPoint<N>>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let seeds = manifold_samples(arm, x, 64, 0.0);
    let opts = TraceOptions {
        step,
        max_step: step,
        ..TraceOptions::default()
    };
    let loops = components(arm, &seeds, x, &opts).unwrap();
    critical_points(arm, x, &loops, 1e-9, &Tolerances::default()).unwrap()
}

/// Every point of `a` is one of `b` and the other way round (to 1e-7 on the torus), and
/// the indices agree.
fn same_points<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    a: &[CriticalPoint<N>],
    b: &[CriticalPoint<N>],
    what: &str,
) {
    let torus = Torus::of_arm(arm);
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: {} against {} points",
        a.len(),
        b.len()
    );
    for p in a {
        let q = b
            .iter()
            .find(|q| torus.distance(&p.theta, &q.theta) < 1e-7)
            .unwrap_or_else(|| panic!("{what}: {:?} is missing", p.theta));
        assert_eq!(p.index, q.index, "{what}");
    }
}

fn step_independent<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: SVector<f64, M>,
    expected: usize,
) where
    A: PlanarArm<N, M, R> + Sync,
{
    let fine = points_at_step(arm, &x, 0.005);
    assert_eq!(fine.len(), expected, "{x:?}");
    for step in [0.01, 0.02, 0.05, 0.1, 0.2] {
        let coarse = points_at_step(arm, &x, step);
        same_points(arm, &fine, &coarse, &format!("{x:?}, step {step}"));
    }
}

/// Targets just after a pair of critical points is born or just before one dies, where
/// the pair's two points lie within a trace step of each other: reading sign changes of g
/// at the trace points alone found 7 of 8 at (0.687, 0) with step 0.1 and 10 of 12 at
/// (2.364, 0) with step 0.2.
#[test]
fn three_r_loop_points_do_not_depend_on_the_step() {
    let arm = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::revolute(2.0),
            Joint::revolute(1.5),
        ],
    )
    .unwrap();
    step_independent(&arm, SVector::from([0.687, 0.0]), 8);
    step_independent(&arm, SVector::from([2.364, 0.0]), 12);
}

/// As above on a pose arm: the trace points alone gave 5 of 8 at (0.78, 0, 0.3), 9 of 12
/// at (1.086, 0, 0.3) and 4 of 8 at (2.228, 0, 0.3) with step 0.2.
#[test]
fn pose_loop_points_do_not_depend_on_the_step() {
    let arm = DhArm::<4, 3, 1>::new(
        Task::Pose,
        [
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.7),
            Joint::revolute(0.5),
        ],
    )
    .unwrap();
    step_independent(&arm, SVector::from([0.78, 0.0, 0.3]), 8);
    step_independent(&arm, SVector::from([1.086, 0.0, 0.3]), 12);
    step_independent(&arm, SVector::from([2.228, 0.0, 0.3]), 8);
}
