//! A study watching a flag stops with `Interrupted` once the flag is raised, whenever
//! that is; with the flag never raised it finds exactly what an unwatched study finds.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use nullspace_analysis::{
    AnalysisError, Circle, Starts, Study, StudyOptions, StudyPath, TrackOptions, interrupt,
};
use nullspace_runtime::{DhArm, Joint, Task};

/// Not the paper's arm: reach 2.8.
fn three_r() -> DhArm<3, 2, 1> {
    DhArm::new(
        Task::Position,
        [
            Joint::revolute(1.1),
            Joint::revolute(0.9),
            Joint::revolute(0.8),
        ],
    )
    .unwrap()
}

fn options() -> StudyOptions {
    StudyOptions {
        target: [2.0, 0.6],
        path: StudyPath::Circle(Circle { r: 0.3, c: 2.1 }),
        map_grid: 16,
        samples: 32,
        starts: Starts::Maxima,
        mesh_grid: 24,
        // looser than the default, the maxima only: the study takes a second, not eleven
        track: TrackOptions {
            rtol: 1e-6,
            atol: 1e-8,
            max_step: 0.05,
            ..TrackOptions::default()
        },
        ..StudyOptions::paper(2.8)
    }
}

#[test]
fn a_raised_flag_stops_the_study_at_any_stage() {
    let (arm, opts) = (three_r(), options());
    let started = Instant::now();
    let whole = Study::run(&arm, &opts).unwrap();
    let full = started.elapsed();
    // raised at a tenth, a third and two thirds of the study's time: always Interrupted,
    // and soon (well within the rest of the study's time)
    for fraction in [0.1, 0.33, 0.66] {
        let flag = Arc::new(AtomicBool::new(false));
        let raiser = Arc::clone(&flag);
        let at = full.mul_f64(fraction);
        let raise = std::thread::spawn(move || {
            std::thread::sleep(at);
            raiser.store(true, Ordering::Relaxed);
            Instant::now()
        });
        let run = interrupt::watching(flag, || Study::run(&arm, &opts));
        let stopped = Instant::now();
        let raised = raise.join().unwrap();
        assert!(
            matches!(run, Err(AnalysisError::Interrupted)),
            "raised at {fraction} of {full:?}: {:?}",
            run.map(|s| s.points.len())
        );
        let late = stopped.saturating_duration_since(raised);
        assert!(
            late < full.mul_f64(0.3).max(Duration::from_millis(200)),
            "stopped {late:?} after the flag"
        );
    }
    // never raised: the same study as without a watch
    let watched =
        interrupt::watching(Arc::new(AtomicBool::new(false)), || Study::run(&arm, &opts)).unwrap();
    assert_eq!(watched.points, whole.points);
    assert_eq!(watched.runs.len(), whole.runs.len());
    for (a, b) in watched.runs.iter().zip(&whole.runs) {
        assert_eq!(a.tracking.outcome, b.tracking.outcome);
        assert_eq!(a.tracking.theta_end, b.tracking.theta_end);
    }
}
