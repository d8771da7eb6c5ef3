//! What the certificates rest on: interval enclosures hold the true values. At random
//! points of random boxes every f64 value of the reference (`DhArm`, written apart from
//! the interpreter's tape) lies in the interpreter's enclosure over the box, for the
//! position, J, D and its derivatives; and at hard points (near kπ/2, huge angles,
//! near D = 0) point enclosures hold the 60-digit values of `enclosure_table.rs`
//! (written by mpmath, see `enclosure_table.py`).

use nalgebra::Const;
use nalgebra::SVector;
use nullspace_codegen::spec::ArmSpec;
use nullspace_interp::Interpreted;
use nullspace_runtime::{
    Enclose, Enclosure, Interval, Joint, JointKind, PlanarArm, Real, Task, Taylor, Taylor2, ToDhArm,
};
use num_dual::{Dual2Vec, DualNum};
use proptest::prelude::*;

#[path = "enclosure_table.rs"]
mod table;

fn arm<const N: usize, const M: usize, const R: usize>(
    task: Task,
    joints: &[Joint],
) -> Interpreted<N, M, R> {
    Interpreted::new(&ArmSpec::of_joints(task, joints), vec![]).expect("dimensions match")
}

/// ⊇ for a value that must be inside, NaN never inside.
fn holds(e: Interval, v: f64, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(v.is_finite(), "{what}: reference value {v}");
    prop_assert!(
        e.contains(v),
        "{what}: {v:e} outside [{:e}, {:e}]",
        e.lo,
        e.hi
    );
    Ok(())
}

/// D = det(J Jᵀ) of a planar chain, J written out by hand (not the tape's, not the
/// runtime's): for num-dual's ∇D and ∇²D, which stay finite where ∇H = ∇D / 2H does not.
fn det_jjt<T: DualNum<Primitive = f64> + Copy>(joints: &[Joint], pose: bool, q: &[T]) -> T {
    let n = joints.len();
    let (mut phi, mut lens, mut angles) = (T::from(0.0), Vec::new(), Vec::new());
    for (j, qj) in joints.iter().zip(q) {
        let revolute = j.kind == JointKind::Revolute;
        phi += T::from(j.theta) + if revolute { *qj } else { T::from(0.0) };
        angles.push(phi);
        lens.push(T::from(j.a) + if revolute { T::from(0.0) } else { *qj });
    }
    let m = if pose { 3 } else { 2 };
    let mut jac = vec![vec![T::from(0.0); n]; m];
    for c in 0..n {
        if joints[c].kind == JointKind::Revolute {
            for k in c..n {
                jac[0][c] -= lens[k] * angles[k].sin();
                jac[1][c] += lens[k] * angles[k].cos();
            }
            if pose {
                jac[2][c] = T::from(1.0);
            }
        } else {
            jac[0][c] = angles[c].cos();
            jac[1][c] = angles[c].sin();
        }
    }
    let g = |a: usize, b: usize| (0..n).fold(T::from(0.0), |s, k| s + jac[a][k] * jac[b][k]);
    if pose {
        let (a, b, c, d, e, f) = (g(0, 0), g(0, 1), g(0, 2), g(1, 1), g(1, 2), g(2, 2));
        a * (d * f - e * e) - b * (b * f - e * c) + c * (b * e - d * c)
    } else {
        g(0, 0) * g(1, 1) - g(0, 1) * g(0, 1)
    }
}

/// Rounding room for a reference value: its computation's own error, some hundred ulps
/// of the largest terms it combines, `scale` (where D, ∇D or ∇²D vanish structurally
/// the reference reads 1e-12 while the enclosure is tightly around 0).
fn room(scale: f64) -> f64 {
    1e-14 * scale.max(1.0)
}

/// The size of the terms D = det(J Jᵀ) sums: (n L)⁴ for reach L (J's entries are at
/// most L, J Jᵀ's n L², the determinant's products of two of those).
fn terms<const N: usize>(joints: &[Joint], q: &SVector<f64, N>) -> f64 {
    let reach: f64 = joints
        .iter()
        .zip(q.iter())
        .map(|(j, v)| {
            j.a.abs()
                + if j.kind == JointKind::Prismatic {
                    v.abs()
                } else {
                    0.0
                }
        })
        .sum();
    (N as f64 * reach.max(1.0)).powi(4)
}

/// Every quantity at points of the box `centre ± half`, against the references, in
/// every enclosure: intervals, first- and second-order Taylor models.
fn contains_reference<const N: usize, const M: usize, const R: usize>(
    joints: &[Joint],
    a: &Interpreted<N, M, R>,
    centre: [f64; N],
    half: [f64; N],
    at: &[[f64; N]],
) -> Result<(), TestCaseError> {
    let x = SVector::<Interval, N>::from_fn(|k, _| {
        Interval::new(centre[k] - half[k], centre[k] + half[k])
    });
    let interval = a.enclose(&x, true);
    let taylor = bounds(a.enclose(
        &SVector::<Taylor<N>, N>::from_fn(|k, _| Taylor::variable(x[k], k)),
        true,
    ));
    let second = bounds(a.enclose(
        &SVector::<Taylor2<N>, N>::from_fn(|k, _| Taylor2::variable(x[k], k)),
        true,
    ));
    for e in [interval, taylor, second] {
        at_points(joints, a, &e, centre, half, at)?;
    }
    Ok(())
}

/// A model over a box, with the interval that holds its values there.
trait Model: Real {
    fn range(&self) -> Interval;
}

impl<const N: usize> Model for Taylor<N> {
    fn range(&self) -> Interval {
        self.bound()
    }
}

impl<const N: usize> Model for Taylor2<N> {
    fn range(&self) -> Interval {
        self.bound()
    }
}

/// A Taylor models' enclosure as intervals: each model's bound over the box.
fn bounds<const N: usize, const M: usize, T: Model>(
    t: Enclosure<N, M, T>,
) -> Enclosure<N, M, Interval> {
    let b = |v: &T| v.range();
    Enclosure {
        position: t.position.map(|v| b(&v)),
        jacobian: t.jacobian.map(|v| b(&v)),
        value: b(&t.value),
        gradient: t.gradient.map(|v| b(&v)),
        second: t
            .second
            .map(|(h, tasks)| (h.map(|v| b(&v)), tasks.map(|m| m.map(|v| b(&v))))),
    }
}

/// The references at points of the box `centre ± half` inside the enclosure `e`.
fn at_points<const N: usize, const M: usize, const R: usize>(
    joints: &[Joint],
    a: &Interpreted<N, M, R>,
    e: &Enclosure<N, M, Interval>,
    centre: [f64; N],
    half: [f64; N],
    at: &[[f64; N]],
) -> Result<(), TestCaseError> {
    let dh = a.to_dh_arm().unwrap();
    let (hd, tasks) = e.second.as_ref().expect("asked for");
    for t in at {
        let q = SVector::<f64, N>::from_fn(|k, _| centre[k] + half[k] * t[k]);
        let (p, j) = (dh.position(&q), dh.jacobian(&q));
        for i in 0..M {
            holds(e.position[i].inflate(room(p.amax())), p[i], "f")?;
            for k in 0..N {
                holds(e.jacobian[(i, k)].inflate(room(j.amax())), j[(i, k)], "J")?;
            }
        }
        let (d, gd, hdd) = num_dual::hessian(
            |x: SVector<Dual2Vec<f64, Const<N>>, N>| det_jjt(joints, M == 3, x.as_slice()),
            &q,
        );
        let scale = terms(joints, &q);
        holds(e.value.inflate(room(scale)), d, "D")?;
        for k in 0..N {
            holds(e.gradient[k].inflate(room(scale)), gd[k], "∇D")?;
            for l in 0..N {
                holds(hd[(k, l)].inflate(room(scale)), hdd[(k, l)], "∇²D")?;
            }
        }
        let th = dh.task_hessians(&q);
        for i in 0..M {
            for k in 0..N {
                for l in 0..N {
                    holds(
                        tasks[i][(k, l)].inflate(room(th[i].amax())),
                        th[i][(k, l)],
                        "∇²f",
                    )?;
                }
            }
        }
    }
    Ok(())
}

fn unit<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    proptest::array::uniform(-1.0..=1.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn a_4r_position_arm_over_random_boxes(
        a in proptest::array::uniform4(0.2..2.0f64),
        centre in proptest::array::uniform4(-4.0..4.0f64),
        half in proptest::array::uniform4(0.0..0.4f64),
        at in proptest::collection::vec(unit::<4>(), 4),
    ) {
        let joints = a.map(Joint::revolute);
        let arm = arm::<4, 2, 2>(Task::Position, &joints);
        contains_reference(&joints, &arm, centre, half, &at)?;
    }

    #[test]
    fn a_prismatic_pose_arm_over_random_boxes(
        a in proptest::array::uniform5(0.2..2.0f64),
        off in -1.0..1.0f64,
        centre in proptest::array::uniform5(-3.0..3.0f64),
        half in proptest::array::uniform5(0.0..0.3f64),
        at in proptest::collection::vec(unit::<5>(), 4),
    ) {
        let joints = [
            Joint::revolute(a[0]),
            Joint::prismatic(a[1]).with_theta(off),
            Joint::revolute(a[2]),
            Joint::revolute(a[3]),
            Joint::revolute(a[4]),
        ];
        let arm = arm::<5, 3, 2>(Task::Pose, &joints);
        contains_reference(&joints, &arm, centre, half, &at)?;
    }

    #[test]
    fn exactly_singular_configurations(
        a in proptest::array::uniform3(0.2..2.0f64),
        base in -3.0..3.0f64,
        fold in prop::sample::select(vec![0.0, std::f64::consts::PI]),
        half in 0.0..1e-6f64,
        at in proptest::collection::vec(unit::<3>(), 3),
    ) {
        // stretched or folded: D = 0 inside the box
        let joints = a.map(Joint::revolute);
        let arm = arm::<3, 2, 1>(Task::Position, &joints);
        contains_reference(&joints, &arm, [base, fold, 0.0], [half, half, half], &at)?;
    }
}

#[test]
fn sine_and_cosine_hold_their_60_digit_values() {
    for &(x, s, c) in table::SIN_COS {
        let (es, ec) = Interval::point(x).sin_cos();
        assert!(
            es.lo <= s.0 && s.1 <= es.hi,
            "sin {x:e}: [{:e}, {:e}] vs {s:?}",
            es.lo,
            es.hi
        );
        assert!(
            ec.lo <= c.0 && c.1 <= ec.hi,
            "cos {x:e}: [{:e}, {:e}] vs {c:?}",
            ec.lo,
            ec.hi
        );
    }
}

#[test]
fn d_near_zero_holds_its_60_digit_value() {
    for &(lengths, q, d) in table::DET {
        let joints: Vec<Joint> = lengths.iter().map(|&a| Joint::revolute(a)).collect();
        let e = match joints.len() {
            3 => {
                arm::<3, 2, 1>(Task::Position, &joints)
                    .enclose(&SVector::from_fn(|k, _| Interval::point(q[k])), false)
                    .value
            }
            4 => {
                arm::<4, 2, 2>(Task::Position, &joints)
                    .enclose(&SVector::from_fn(|k, _| Interval::point(q[k])), false)
                    .value
            }
            n => unreachable!("the table has n = 3 and 4, not {n}"),
        };
        assert!(
            e.lo <= d.0 && d.1 <= e.hi,
            "D at {q:?}: [{:e}, {:e}] vs {d:?}",
            e.lo,
            e.hi
        );
    }
}

/// The enclosures as an accuracy proof along the paths of docs/accuracy.md: at each f64
/// configuration, the point enclosure (outward-rounded) of f, J, D, ∇D and ∇²D holds the
/// f64 evaluation of the same expressions exactly (round-to-nearest lies inside
/// outward rounding, op by op), and its relative width is a proven bound on that
/// evaluation's error. The generated code's D (another expression of D, Cauchy–Binet) is
/// checked against the enclosure too. `-- --nocapture` prints the widths the doc quotes.
fn widths_along<const N: usize, const M: usize, const R: usize>(
    name: &str,
    a: &Interpreted<N, M, R>,
    path: &dyn Fn(f64) -> [f64; N],
) -> (usize, usize) {
    let rel = |e: Interval| e.width() / e.mid().abs().max(f64::MIN_POSITIVE);
    let worst = |es: &mut dyn Iterator<Item = Interval>| {
        let all: Vec<Interval> = es.collect();
        let scale = all.iter().map(|e| e.mid().abs()).fold(0.0, f64::max);
        all.iter().map(|e| e.width()).fold(0.0, f64::max) / scale.max(f64::MIN_POSITIVE)
    };
    println!(
        "\n{name}\n| ε | D | width/|D| | ∇D: width/‖∇D‖ | ∇²D: width/‖∇²D‖ | J: width/‖J‖ | generated D inside |"
    );
    println!("|---|---|---|---|---|---|---|");
    let (mut inside, mut rows) = (0, 0);
    for k in 0..=14 {
        let eps = 10f64.powf(-(k as f64) / 2.0);
        let q = SVector::<f64, N>::from(path(eps));
        let e = a.enclose(&q.map(Interval::point), true);
        let f = a.enclose(&q, true);
        let (h, tasks) = e.second.as_ref().unwrap();
        let (hf, tasks_f) = f.second.as_ref().unwrap();
        // the same expressions in f64: inside, with no room at all
        let pairs = e
            .position
            .iter()
            .zip(f.position.iter())
            .chain(e.jacobian.iter().zip(f.jacobian.iter()))
            .chain([(&e.value, &f.value)])
            .chain(e.gradient.iter().zip(f.gradient.iter()))
            .chain(h.iter().zip(hf.iter()))
            .chain(tasks.iter().flatten().zip(tasks_f.iter().flatten()));
        for (i, v) in pairs {
            assert!(
                v.is_finite() && i.contains(*v),
                "{name}, ε = {eps:e}: {v:e} outside [{:e}, {:e}]",
                i.lo,
                i.hi
            );
        }
        let generated = a.evaluate(&q).det_jjt;
        rows += 1;
        if e.value.contains(generated) {
            inside += 1;
        }
        println!(
            "| {eps:.0e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {} |",
            e.value.mid(),
            rel(e.value),
            worst(&mut e.gradient.iter().copied()),
            worst(&mut h.iter().copied()),
            worst(&mut e.jacobian.iter().copied()),
            if e.value.contains(generated) {
                "yes"
            } else {
                "no"
            }
        );
    }
    (inside, rows)
}

#[test]
fn point_enclosures_bound_the_f64_errors_near_singularities() {
    let paper = arm::<3, 2, 1>(Task::Position, &[3.0, 2.5, 2.0].map(Joint::revolute));
    widths_along(
        "paper arm, stretched: θ = (0.3, ε, −0.7ε)",
        &paper,
        &|e| [0.3, e, -0.7 * e],
    );
    widths_along(
        "paper arm, folded: θ = (0.3, π − ε, ε/2)",
        &paper,
        &|e| [0.3, std::f64::consts::PI - e, 0.5 * e],
    );
    let six = arm::<6, 2, 4>(
        Task::Position,
        &[1.0, 0.9, 0.8, 0.7, 0.6, 0.5].map(Joint::revolute),
    );
    widths_along(
        "6R position arm, stretched: θ = (0.3, ε·w)",
        &six,
        &|e| [0.3, e, -0.5 * e, 0.8 * e, -0.3 * e, 0.6 * e],
    );
}
