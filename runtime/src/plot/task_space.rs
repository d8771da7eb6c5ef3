//! The task space: the desired path and where the tip went.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, JOINT_COLORS, PlotError, draw_err};

/// A path in task space: legend label, points, and whether the run ended at a singularity.
///
/// # Example
/// ```
/// use nullspace_runtime::plot::{TaskPath, write_task_paths};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-path-{}", std::process::id()));
/// let p: TaskPath = ("start #0".into(), vec![(2.0, 0.0), (3.0, 1.0)], false);
/// let files = write_task_paths(&[(2.0, 0.0), (4.0, 0.0)], &[p], &dir, "paths").unwrap();
/// // its label is in the legend
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("start #0"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub type TaskPath = (String, Vec<(f64, f64)>, bool);

/// Task space: the desired path and the end-effector path of each run.
///
/// # Example
/// ```
/// use nullspace_runtime::plot::{Figure, TaskSpaceFigure};
/// let desired = [(2.0, 0.0), (3.0, 1.0), (4.0, 0.0)];
/// assert_eq!(TaskSpaceFigure { desired: &desired, runs: &[] }.size(), (800, 800));
/// ```
pub struct TaskSpaceFigure<'a> {
    /// The desired path.
    pub desired: &'a [(f64, f64)],
    /// Each run's path of the tip.
    pub runs: &'a [TaskPath],
}

impl Figure for TaskSpaceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (800, 800)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw_paths(root, self.desired, self.runs)
    }
}

/// Writes a [`TaskSpaceFigure`].
///
/// # Errors
/// As [`Figure::write`].
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
/// use nullspace_runtime::plot::write_task_paths;
/// let desired = [(2.0, 0.0), (3.0, 1.0), (4.0, 0.0)];
/// let run = ("run".to_string(), desired.to_vec(), false);
/// assert_eq!(write_task_paths(&desired, &[run], &dir, "paths").unwrap().len(), 2);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_task_paths(
    desired: &[(f64, f64)],
    runs: &[TaskPath],
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, PlotError> {
    TaskSpaceFigure { desired, runs }.write(dir, stem)
}

fn draw_paths<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    desired: &[(f64, f64)],
    runs: &[TaskPath],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let all = desired.iter().chain(runs.iter().flat_map(|r| r.1.iter()));
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        lo = lo.min(x).min(y);
        hi = hi.max(x).max(y);
    }
    let pad = 0.1 * (hi - lo).max(1.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Task space: desired path and end-effector paths",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d((lo - pad)..(hi + pad), (lo - pad)..(hi + pad))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("x1")
        .y_desc("x2")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(
            desired.iter().copied(),
            BLACK.stroke_width(4),
        ))
        .map_err(draw_err)?
        .label("desired path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(4)));
    for (k, (label, path, singular)) in runs.iter().enumerate() {
        let color = JOINT_COLORS[k % JOINT_COLORS.len()];
        chart
            .draw_series(LineSeries::new(path.iter().copied(), color.stroke_width(2)))
            .map_err(draw_err)?
            .label(label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        if *singular && let Some(&end) = path.last() {
            chart
                .draw_series(std::iter::once(Cross::new(end, 8, color.stroke_width(3))))
                .map_err(draw_err)?;
        }
    }
    chart
        .draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, BLACK.filled())))
        .map_err(draw_err)?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(draw_err)?;
    root.present().map_err(draw_err)
}
