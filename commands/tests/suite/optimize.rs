//! `optimize` against a dense sweep of the same objective, its determinism, its bounds and
//! constraint, and its refusals.

use std::path::Path;

use nullspace_commands::Error;
use nullspace_commands::optimize::{
    Method, Objective, PENALTY, Request, Term, Variable, gradient_at, objective_at, optimize,
};
use nullspace_interp::description::Description;

fn paper() -> Description {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    nullspace_commands::load(&root.join("examples/paper.toml")).unwrap()
}

fn request(d: &Description, vary: &[&str], objective: &str) -> Request {
    Request {
        vary: vary
            .iter()
            .map(|v| Variable::parse(d, v).unwrap())
            .collect(),
        objective: Objective::parse(objective).unwrap(),
        restarts: 2,
        iterations: 30,
        ..Request::default()
    }
}

/// One variable: the optimum is at least the best of a 61-point sweep of the same
/// objective, and within one of the sweep's steps of where that best lies.
#[test]
fn the_optimum_agrees_with_a_dense_sweep() {
    let d = paper();
    for objective in ["two_stage_margin", "two_stage_margin + 0.1 * sfs_fraction"] {
        let r = request(&d, &["a3=1.5:3"], objective);
        let best = optimize(&d, "paper.toml", &r).unwrap();
        let step = 1.5 / 60.0;
        let sweep: Vec<(f64, f64)> = (0..=60)
            .map(|i| {
                let a = 1.5 + step * f64::from(i);
                (a, objective_at(&d, "paper.toml", &r, &[a]).unwrap().0)
            })
            .collect();
        let (at, top) = sweep
            .iter()
            .copied()
            .fold(
                (f64::NAN, f64::NEG_INFINITY),
                |b, p| if p.1 > b.1 { p } else { b },
            );
        assert!(
            best.objective >= top - 1e-9,
            "{objective}: {} < sweep's {top}",
            best.objective
        );
        assert!(
            (best.x[0] - at).abs() <= step,
            "{objective}: at {} vs {at}",
            best.x[0]
        );
        // the answer is what objective_at says of it
        assert_eq!(
            objective_at(&d, "paper.toml", &r, &best.x).unwrap().0,
            best.objective
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_trace_and_another_seed_another() {
    let d = paper();
    let r = Request {
        iterations: 10,
        ..request(&d, &["a2=2:3", "a3=1.5:3"], "two_stage_margin")
    };
    let a = optimize(&d, "paper.toml", &r).unwrap();
    let b = optimize(&d, "paper.toml", &r).unwrap();
    assert_eq!(a.trace, b.trace);
    let c = optimize(&d, "paper.toml", &Request { seed: 5, ..r }).unwrap();
    assert_ne!(a.trace[0].x, c.trace[0].x);
}

#[test]
fn bounds_and_the_length_constraint_hold() {
    let d = paper();
    let free = request(&d, &["a1=2:4", "a3=1:4"], "two_stage_margin");
    let capped = Request {
        max_total_length: Some(7.5),
        ..free.clone()
    };
    for r in [&free, &capped] {
        let best = optimize(&d, "paper.toml", r).unwrap();
        for (v, x) in r.vary.iter().zip(&best.x) {
            assert!((v.lo..=v.hi).contains(x), "{} = {x}", v.name);
        }
        let total: f64 = 2.5 + best.x.iter().sum::<f64>();
        if let Some(l) = r.max_total_length {
            assert!(total <= l + 1e-12, "Σa = {total}");
        }
        assert!(best.objective > 0.0, "{best:?}");
    }
    // outside the constraint: the penalty, less the violation
    let (v, terms) = objective_at(&d, "paper.toml", &capped, &[4.0, 4.0]).unwrap();
    assert_eq!((v, terms), (PENALTY - 3.0, [None; 4]));
    // the reach: the circle (1, 3) reaches |x| = 4, beyond a1 + 2.5 + a3 = 3.5
    let short = Request {
        within_reach: true,
        ..request(&d, &["a1=0.1:4", "a3=0.1:4"], "two_stage_margin")
    };
    let (v, _) = objective_at(&d, "paper.toml", &short, &[0.5, 0.5]).unwrap();
    assert_eq!(v, PENALTY - 0.5);
}

/// The margin is a minimum over the tracker's steps: halving the largest step moves it
/// by less than 1 %.
#[test]
fn halving_the_step_changes_the_margin_little() {
    let d = paper();
    let r = request(&d, &["a3=1.5:3"], "two_stage_margin");
    for a in [2.0, 2.7] {
        let coarse = objective_at(&d, "paper.toml", &r, &[a]).unwrap().0;
        let mut fine = r.clone();
        fine.task.max_step /= 2.0;
        let fine = objective_at(&d, "paper.toml", &fine, &[a]).unwrap().0;
        assert!(
            coarse > 0.0 && (coarse - fine).abs() < 0.01 * fine,
            "{coarse} vs {fine}"
        );
    }
}

/// The terms on the paper's design: the two-stage run completes the circle (Section IV),
/// the invertible annulus holds the circle's radii 2 to 4, and the SFS fraction is the
/// sweep's.
#[test]
fn the_terms_on_the_papers_design() {
    let d = paper();
    let r = request(
        &d,
        &["a3=1.5:3"],
        "two_stage_margin + invertible_range + sfs_fraction",
    );
    let (_, [margin, range, sfs, _]) = objective_at(&d, "paper.toml", &r, &[2.0]).unwrap();
    let (margin, range, sfs) = (margin.unwrap(), range.unwrap(), sfs.unwrap());
    assert!(margin > 0.0 && margin <= 1.0, "{margin}");
    assert!(range >= 2.0, "{range}");
    let sweep = nullspace_commands::sweep::design(
        &d,
        "paper.toml",
        &nullspace_commands::sweep::Request {
            grid: r.task.grid,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(Some(sfs), sweep.sfs_fraction);
    // a failing design scores how far it got, below zero: with a1 = 1 and a3 = 0.1 the run
    // meets an algorithmic singularity at t ≈ 0.14 (as `sweep` reports it)
    let short = request(&d, &["a1=0.5:2", "a3=0.05:0.6"], "two_stage_margin");
    let (v, _) = objective_at(&d, "paper.toml", &short, &[1.0, 0.1]).unwrap();
    assert!((v - (0.142 - 1.0)).abs() < 0.01, "{v}");
}

#[test]
fn bad_variables_bounds_and_objectives_are_refused_by_field() {
    let d = paper();
    let field = |e: Error| match e {
        Error::Invalid { field, message } => format!("{field}: {message}"),
        other => panic!("{other:?}"),
    };
    for (text, says) in [
        ("a4=1:2", "vary: `a4`: the arm has joints 1 to 3"),
        ("a0=1:2", "vary: `a0`: the arm has joints 1 to 3"),
        (
            "b2=1:2",
            "vary: `b2`: name a link length aK, an offset thetaK",
        ),
        ("a2=3:1", "vary: `a2`: LO (3) must be below HI (1)"),
        ("a2=1:inf", "vary: `a2`: `inf` is not a finite number"),
        ("a2", "vary: `a2`: give NAME=LO:HI"),
        ("a2=1", "vary: `1`: give the bounds as LO:HI"),
    ] {
        let e = field(Variable::parse(&d, text).unwrap_err());
        assert!(e.starts_with(says), "{text}: {e}");
    }
    for (text, says) in [
        ("", "objective: column 1: a term is missing"),
        (
            "two_stage_margin +",
            "objective: column 19: a term is missing",
        ),
        ("0.5", "objective: column 1: a weight without an objective"),
        (
            "sfs_fraction * sfs_fraction",
            "objective: column 16: a term multiplies another",
        ),
        ("margin", "objective: column 1: `margin` is no objective"),
    ] {
        let e = field(Objective::parse(text).unwrap_err());
        assert!(e.starts_with(says), "{text:?}: {e}");
    }
    assert_eq!(
        Objective::parse("-1e-2*sfs_fraction+ two_stage_margin")
            .unwrap()
            .terms,
        vec![(-0.01, Term::SfsFraction), (1.0, Term::TwoStageMargin)]
    );
    let ok = request(&d, &["a3=1.5:3"], "two_stage_margin");
    for (bad, says) in [
        (
            Request {
                vary: vec![],
                ..ok.clone()
            },
            "vary: no variable",
        ),
        (
            Request {
                vary: vec![ok.vary[0].clone(), ok.vary[0].clone()],
                ..ok.clone()
            },
            "vary: `a3` is given twice",
        ),
        (
            Request {
                restarts: 0,
                ..ok.clone()
            },
            "restarts:",
        ),
        (
            Request {
                iterations: 0,
                ..ok.clone()
            },
            "iterations:",
        ),
        (
            Request {
                max_total_length: Some(-1.0),
                ..ok.clone()
            },
            "max_total_length:",
        ),
    ] {
        let e = field(optimize(&d, "paper.toml", &bad).unwrap_err());
        assert!(e.starts_with(says), "{e}");
    }
}

/// The design gradient of start_h (envelope theorem, num-dual through the tape) against
/// central differences of the objective, in a length, an offset and on a 4R arm.
#[test]
fn the_design_gradient_agrees_with_central_differences() {
    let d = paper();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let four = nullspace_commands::load(&root.join("examples/four_r.toml")).unwrap();
    let cases = [
        (
            &d,
            vec!["a2=1.5:3.5", "a3=1:3", "theta3=-0.5:0.5"],
            vec![2.5, 2.0, 0.1],
            (1.0, 3.0),
        ),
        (
            &four,
            vec!["a3=0.4:1.2", "a4=0.3:1.0"],
            vec![0.8, 0.6],
            (0.3, 2.0),
        ),
    ];
    for (arm, vary, x, (r, c)) in cases {
        let mut request = request(arm, &vary, "start_h");
        request.task.path =
            nullspace_analysis::StudyPath::Circle(nullspace_analysis::Circle { r, c });
        let (h, g) = gradient_at(arm, "arm.toml", &request, &x).unwrap();
        assert_eq!(h, objective_at(arm, "arm.toml", &request, &x).unwrap().0);
        for k in 0..x.len() {
            let at = |dx: f64| {
                let mut y = x.clone();
                y[k] += dx;
                objective_at(arm, "arm.toml", &request, &y).unwrap().0
            };
            let fd = (at(1e-6) - at(-1e-6)) / 2e-6;
            assert!(
                (g[k] - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                "{}: {} vs {fd}",
                vary[k],
                g[k]
            );
        }
    }
}

/// The gradient method on start_h: inside the bounds, at least the best of a dense sweep
/// of the same objective; it refuses the objectives that are not differentiable.
#[test]
fn the_gradient_method_maximises_start_h_and_refuses_other_objectives() {
    let d = paper();
    // (H* grows with the third link here: the optimum is the upper bound, 4)
    let r = Request {
        method: Method::Gradient,
        ..request(&d, &["a3=0.5:4"], "start_h")
    };
    let best = optimize(&d, "paper.toml", &r).unwrap();
    assert!((0.5..=4.0).contains(&best.x[0]), "{best:?}");
    let top = (0..=70)
        .map(|i| {
            objective_at(&d, "paper.toml", &r, &[0.5 + 0.05 * f64::from(i)])
                .unwrap()
                .0
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(best.objective >= top - 1e-9, "{} < {top}", best.objective);
    assert!((best.x[0] - 4.0).abs() < 1e-6, "{best:?}");
    let e = optimize(
        &d,
        "paper.toml",
        &Request {
            method: Method::Gradient,
            ..request(&d, &["a3=0.5:4"], "two_stage_margin")
        },
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("method: the gradient method needs a differentiable objective"),
        "{e}"
    );
}
