//! A study with a time limit: whatever the limit, a record whole in what it holds (every
//! critical point; tracking from a prefix of the starts, two runs each; the stages after
//! tracking done or listed as not done) and nothing listed that was done. Not the
//! paper's arms: a 3R (whole maps) and a 4R (a slice map, the SFS by sampling).

use nullspace_analysis::{Circle, Starts, Study, StudyOptions, StudyPath, TrackOptions};
use nullspace_runtime::{DhArm, Joint, PlanarArm, Task};

fn options(time_limit: Option<f64>) -> StudyOptions {
    StudyOptions {
        target: [1.9, 0.5],
        path: StudyPath::Circle(Circle { r: 0.3, c: 2.0 }),
        map_grid: 16,
        samples: 32,
        mesh_grid: 24,
        starts: Starts::Maxima,
        track: TrackOptions {
            rtol: 1e-6,
            atol: 1e-8,
            max_step: 0.05,
            ..TrackOptions::default()
        },
        time_limit,
        ..StudyOptions::paper(3.0)
    }
}

/// The record holds what it says and says what it lacks.
fn consistent<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + Sync),
    whole: &Study<N>,
    limit: Option<f64>,
) {
    let s = Study::run(arm, &options(limit)).unwrap();
    // the critical points are always all there, in the same order
    let thetas = |s: &Study<N>| s.points.iter().map(|p| p.theta).collect::<Vec<_>>();
    assert_eq!(thetas(&s), thetas(whole));
    // tracking from a prefix of the starts, two runs each
    assert!(s.runs.len() <= whole.runs.len() && s.runs.len() % 2 == 0);
    for (a, b) in s.runs.iter().zip(&whole.runs) {
        assert_eq!((a.start, a.method), (b.start, b.method));
    }
    let not_done = s.partial.as_ref().map_or(&[][..], |p| &p.not_done[..]);
    let says = |what: &str| not_done.iter().any(|d| d.contains(what));
    assert_eq!(
        says("tracking from"),
        s.runs.len() < whole.runs.len(),
        "{not_done:?}"
    );
    let stopped = s
        .runs
        .iter()
        .any(|r| r.tracking.outcome == nullspace_analysis::Outcome::TimeLimit);
    assert_eq!(says("the limit stopped"), stopped, "{not_done:?}");
    assert_eq!(
        says("map"),
        s.map.is_none() && whole.map.is_some(),
        "{not_done:?}"
    );
    assert_eq!(
        says("SFS"),
        s.sfs.is_none() && whole.sfs.is_some(),
        "{not_done:?}"
    );
    assert_eq!(s.partial.is_some(), !not_done.is_empty());
    if let Some(p) = &s.partial {
        assert_eq!(Some(p.time_limit), limit);
        assert!(s.to_string().contains("Partial: the time limit of"));
    }
}

fn each_limit<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + Sync),
) {
    let whole = Study::run(arm, &options(None)).unwrap();
    assert!(whole.partial.is_none() && !whole.runs.is_empty());
    // a limit reached at once skips everything after the critical points
    let s = Study::run(arm, &options(Some(1e-9))).unwrap();
    assert!(s.runs.is_empty() && s.map.is_none() && s.sfs.is_none());
    assert!(s.partial.unwrap().not_done[0].starts_with("tracking from"));
    // a limit far away changes nothing
    let s = Study::run(arm, &options(Some(1e6))).unwrap();
    assert!(s.partial.is_none());
    assert_eq!(
        format!("{:?}", s.summary(None).tracking),
        format!("{:?}", whole.summary(None).tracking)
    );
    // limits in between: wherever the limit falls, the record is consistent
    for limit in [1e-3, 0.1] {
        consistent(arm, &whole, Some(limit));
    }
}

fn three_r() -> DhArm<3, 2, 1> {
    DhArm::new(
        Task::Position,
        [
            Joint::revolute(1.2),
            Joint::revolute(1.0),
            Joint::revolute(0.8),
        ],
    )
    .unwrap()
}

#[test]
fn a_3r_study_is_whole_in_what_it_holds() {
    let arm = three_r();
    each_limit(&arm);
}

#[test]
fn a_4r_study_is_whole_in_what_it_holds() {
    let arm = DhArm::<4, 2, 2>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.7),
            Joint::revolute(0.5),
        ],
    )
    .unwrap();
    each_limit(&arm);
}

/// A stage under way is stopped by the limit, not only the stages after it: a 2048² map
/// (seconds of work) that has started is cut short, and the record says so.
#[test]
fn a_map_under_way_is_stopped() {
    let arm = three_r();
    let mut started = false;
    for limit in [0.5, 1.0, 2.0, 4.0] {
        let options = StudyOptions {
            map_grid: 2048,
            starts: Starts::Maxima,
            ..options(Some(limit))
        };
        let mut map = false;
        let s = Study::run_observed(&arm, &options, &mut |stage| {
            map |= matches!(stage, nullspace_analysis::Stage::Map { .. });
        })
        .unwrap();
        let not_done = s.partial.map(|p| p.not_done).unwrap_or_default();
        assert!(
            s.map.is_none() && not_done.iter().any(|d| d.contains("map")),
            "limit {limit}: {not_done:?}"
        );
        if map {
            started = true;
            break;
        }
    }
    // (the tracking before it takes well under half a second on any machine)
    assert!(started, "the map never started within 4 s");
}
