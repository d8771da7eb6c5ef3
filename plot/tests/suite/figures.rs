//! Text in the figures reads at a glance: in the maps (Figs. 2–3) of the paper's arm, of
//! a 4R arm's slice and in the 4R arm's manifold figure, every label's box — computed from the embedded font's metrics, as
//! the figure placed it — lies inside the plotting area, overlaps no other label and not
//! the legend, the legend lies inside the plotting area and the title inside the figure.

use nullspace_analysis::{Circle, Study, StudyOptions, StudyPath, TrackOptions};
use nullspace_plot::{StudyFigures, TextLayout};
use nullspace_runtime::{DhArm, Joint, Task};

fn check(name: &str, l: &TextLayout) {
    assert!(
        l.title.inside(&l.figure),
        "{name}: title {:?} leaves {:?}",
        l.title,
        l.figure
    );
    if let Some(legend) = l.legend {
        assert!(
            legend.inside(&l.area),
            "{name}: legend {legend:?} leaves {:?}",
            l.area
        );
    }
    for (i, a) in l.labels.iter().enumerate() {
        assert!(
            a.bounds.inside(&l.area),
            "{name}: label {i} {:?} leaves {:?}",
            a.bounds,
            l.area
        );
        if let Some(legend) = l.legend {
            assert!(
                !a.bounds.overlaps(&legend),
                "{name}: label {i} under the legend"
            );
        }
        for (j, b) in l.labels.iter().enumerate().skip(i + 1) {
            assert!(
                !a.bounds.overlaps(&b.bounds),
                "{name}: labels {i} and {j} overlap: {:?} {:?}",
                a.bounds,
                b.bounds
            );
        }
    }
}

#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn labels_are_neither_clipped_nor_overlapping() {
    let track = TrackOptions {
        rtol: 1e-6,
        atol: 1e-8,
        max_step: 0.05,
        ..TrackOptions::default()
    };
    let paper = Study::run(
        &DhArm::paper(),
        &StudyOptions {
            map_grid: 128,
            track,
            ..StudyOptions::paper(7.5)
        },
    )
    .unwrap();
    let four_r = DhArm::<4, 2, 2>::new(
        Task::Position,
        [
            Joint::revolute(1.2),
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.6),
        ],
    )
    .unwrap();
    let options = StudyOptions {
        target: [1.7, 0.0],
        path: StudyPath::Circle(Circle { r: 0.3, c: 2.0 }),
        samples: 128,
        map_grid: 64,
        track,
        ..StudyOptions::paper(3.6)
    };
    let sliced = Study::run(&four_r, &options).unwrap();
    let mut checked = 0;
    for (study, name) in [
        (paper.text_layouts().unwrap(), "paper"),
        (sliced.text_layouts().unwrap(), "4R slice"),
    ] {
        for (stem, layout) in &study {
            check(&format!("{name} {stem}"), layout);
            checked += layout.labels.len();
        }
    }
    // Fig. 3 of the paper labels 12 critical and 10 algorithmic points, the 4R manifold 26
    assert!(checked >= 22 + 26, "{checked} labels");
    assert!(
        sliced
            .text_layouts()
            .unwrap()
            .iter()
            .any(|(s, _)| s == "manifold")
    );
}

/// The check above fails on a layout that clips or overlaps.
#[test]
fn the_check_can_fail() {
    use nullspace_plot::{PixelBox, Placed};
    let b = |left, top| PixelBox {
        left,
        top,
        right: left + 50,
        bottom: top + 15,
    };
    let label = |left, top| Placed {
        at: (left, top),
        bounds: b(left, top),
        leader: false,
    };
    let area = PixelBox {
        left: 0,
        top: 0,
        right: 100,
        bottom: 100,
    };
    let layout = |labels| TextLayout {
        figure: area,
        area,
        title: b(0, 0),
        labels,
        legend: None,
    };
    let overlapping = layout(vec![label(10, 10), label(20, 15)]);
    assert!(std::panic::catch_unwind(|| check("overlap", &overlapping)).is_err());
    let clipped = layout(vec![label(80, 10)]);
    assert!(std::panic::catch_unwind(|| check("clipped", &clipped)).is_err());
    check("fine", &layout(vec![label(10, 10), label(10, 40)]));
}
