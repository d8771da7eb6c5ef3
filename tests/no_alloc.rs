//! The generated bundle, the map kernel and one step of the extended Jacobian method allocate nothing:
//! a global allocator counts every allocation made while they run.
//!
//! `assert_no_alloc` counts only with debug assertions (its release build is a no-op
//! without counters), so under `--release` this binary is empty rather than unbuildable.
#![cfg(debug_assertions)]

use assert_no_alloc::{AllocDisabler, assert_no_alloc, reset_violation_count, violation_count};
use nullspace::analysis::extended_jacobian_velocity;
use nullspace::{PlanarArm, SVector};

#[global_allocator]
static ALLOCATOR: AllocDisabler = AllocDisabler;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: l2 },
    prismatic { a: 0.5, theta: 0.3 },
    revolute { a: 0.8 },
    revolute { a: 0.4 },
)]
struct Arm {
    l2: f64,
}

#[test]
fn the_bundle_the_map_kernel_and_a_tracking_step_do_not_allocate() {
    let arm = Arm { l2: 0.9 };
    let q = SVector::from([0.2, 0.7, 0.3, -0.4, 0.9]);
    let x = arm.position(&q);
    // the counter works: an allocation inside is seen
    reset_violation_count();
    assert_no_alloc(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(
        violation_count(),
        2,
        "the counting allocator sees the allocation and the free of one Vec"
    );

    reset_violation_count();
    let (e, dq) = assert_no_alloc(|| {
        let e = arm.evaluate(&q);
        let (g, y) = arm.optimality_constraint(&q);
        let cell = arm.map_cell(&q);
        std::hint::black_box(cell);
        std::hint::black_box(arm.bias_acceleration(&q, &q));
        let dq = extended_jacobian_velocity(&arm, &x, &SVector::from([0.1, 0.0, 0.0]), 10.0, &q);
        std::hint::black_box((g, y));
        (e, dq)
    });
    assert_eq!(
        violation_count(),
        0,
        "no allocation in evaluate, optimality_constraint, map_cell, bias_acceleration or a step"
    );
    assert!(e.manipulability > 0.0 && dq.is_some());
}
