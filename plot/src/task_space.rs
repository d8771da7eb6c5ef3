//! The task space: the desired path, where the tip went, and the arm drawn at each start
//! and where a run stopped early.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, JOINT_COLORS, PlotError, RGBColor, draw_err};
use nullspace_runtime::JointKind;

/// A path in task space: legend label, points, and whether the run ended at a singularity.
///
/// # Example
/// ```
/// use nullspace_plot::{TaskPath, write_task_paths};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-path-{}", std::process::id()));
/// let p: TaskPath = ("start #0".into(), vec![(2.0, 0.0), (3.0, 1.0)], false);
/// let files = write_task_paths(&[(2.0, 0.0), (4.0, 0.0)], &[p], &dir, "paths").unwrap();
/// // its label is in the legend
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("start #0"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub type TaskPath = (String, Vec<(f64, f64)>, bool);

/// The arm at one configuration: links as segments, revolute joints as circles,
/// prismatic joints as slides (a sleeve on their link), the base a square, the tip a dot.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, JointKind};
/// use nullspace_plot::{ArmDrawing, RGBColor};
/// let frames = DhArm::paper().frames(&[0.1, 0.5, 0.5].into());
/// let arm = ArmDrawing { frames, kinds: vec![JointKind::Revolute; 3], color: RGBColor(31, 119, 180), faded: false };
/// assert_eq!(arm.frames.len(), arm.kinds.len() + 1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ArmDrawing {
    /// Base, the end of each link, the tip ([`DhArm::frames`](nullspace_runtime::DhArm::frames)).
    pub frames: Vec<[f64; 2]>,
    /// Joint kinds, base to tip.
    pub kinds: Vec<JointKind>,
    /// Colour of the links.
    pub color: RGBColor,
    /// Drawn lighter (where a run stopped rather than where it began).
    pub faded: bool,
}

/// Task space: the desired path, the end-effector path of each run, and arms.
///
/// # Example
/// ```
/// use nullspace_plot::{Figure, TaskSpaceFigure};
/// let desired = [(2.0, 0.0), (3.0, 1.0), (4.0, 0.0)];
/// assert_eq!(TaskSpaceFigure { desired: &desired, runs: &[], arms: &[] }.size(), (1050, 800));
/// ```
pub struct TaskSpaceFigure<'a> {
    /// The desired path.
    pub desired: &'a [(f64, f64)],
    /// Each run's path of the tip.
    pub runs: &'a [TaskPath],
    /// Arms to draw under the paths.
    pub arms: &'a [ArmDrawing],
}

impl Figure for TaskSpaceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1050, 800)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw_paths(root, self.desired, self.runs, self.arms)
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
/// use nullspace_plot::write_task_paths;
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
    TaskSpaceFigure {
        desired,
        runs,
        arms: &[],
    }
    .write(dir, stem)
}

fn draw_paths<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    desired: &[(f64, f64)],
    runs: &[TaskPath],
    arms: &[ArmDrawing],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    // the legend beside the chart, not over the data
    let (root, side) = root.split_horizontally(800);
    let joints = arms
        .iter()
        .flat_map(|a| a.frames.iter().map(|p| (p[0], p[1])));
    let all: Vec<(f64, f64)> = desired
        .iter()
        .copied()
        .chain(runs.iter().flat_map(|r| r.1.iter().copied()))
        .chain(joints)
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in &all {
        lo = lo.min(x).min(y);
        hi = hi.max(x).max(y);
    }
    let pad = 0.1 * (hi - lo).max(1.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Task space: desired path, end-effector paths, the arm at the two-stage start",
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
    for arm in arms {
        draw_arm(&mut chart, arm)?;
    }
    chart
        .draw_series(LineSeries::new(
            desired.iter().copied(),
            BLACK.stroke_width(4),
        ))
        .map_err(draw_err)?;
    for (k, (_, path, singular)) in runs.iter().enumerate() {
        let color = JOINT_COLORS[k % JOINT_COLORS.len()];
        chart
            .draw_series(LineSeries::new(path.iter().copied(), color.stroke_width(2)))
            .map_err(draw_err)?;
        if *singular && let Some(&end) = path.last() {
            chart
                .draw_series(std::iter::once(Cross::new(end, 8, color.stroke_width(3))))
                .map_err(draw_err)?;
        }
    }
    chart
        .draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, BLACK.filled())))
        .map_err(draw_err)?;
    let mut entries: Vec<(String, RGBColor, u32)> =
        vec![("desired path".into(), RGBColor(0, 0, 0), 4)];
    entries.extend(
        runs.iter()
            .enumerate()
            .map(|(k, r)| (r.0.clone(), JOINT_COLORS[k % JOINT_COLORS.len()], 2)),
    );
    let rows = ((side.dim_in_pixel().1 as usize).saturating_sub(80)) / 20;
    let shown = entries.len().min(rows.max(1));
    for (k, (label, color, width)) in entries.iter().take(shown).enumerate() {
        let y = 60 + 20 * k as i32;
        side.draw(&PathElement::new(
            vec![(10, y), (34, y)],
            color.stroke_width(*width),
        ))
        .map_err(draw_err)?;
        side.draw(&Text::new(label.clone(), (42, y - 8), ("sans-serif", 14)))
            .map_err(draw_err)?;
    }
    if entries.len() > shown {
        side.draw(&Text::new(
            format!("… and {} more", entries.len() - shown),
            (42, 60 + 20 * shown as i32 - 8),
            ("sans-serif", 14),
        ))
        .map_err(draw_err)?;
    }
    side.present().map_err(draw_err)?;
    root.present().map_err(draw_err)
}

/// One arm on the chart, links first, then joints on top.
pub(crate) fn draw_arm<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    arm: &ArmDrawing,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let alpha = if arm.faded { 0.35 } else { 0.9 };
    let link = arm.color.mix(alpha).stroke_width(4);
    let edge = BLACK.mix(alpha).stroke_width(2);
    let p: Vec<(f64, f64)> = arm.frames.iter().map(|f| (f[0], f[1])).collect();
    chart
        .draw_series(
            p.windows(2)
                .map(|w| PathElement::new(vec![w[0], w[1]], link)),
        )
        .map_err(draw_err)?;
    for (k, kind) in arm.kinds.iter().enumerate() {
        let (a, b) = (p[k], p[k + 1]);
        match kind {
            JointKind::Revolute => {
                chart
                    .draw_series(std::iter::once(Circle::new(a, 5, WHITE.filled())))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Circle::new(a, 5, edge)))
                    .map_err(draw_err)?;
            }
            JointKind::Prismatic => {
                // a sleeve over the first 40 % of the link: the joint slides the rest
                let s = (a.0 + 0.4 * (b.0 - a.0), a.1 + 0.4 * (b.1 - a.1));
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![a, s],
                        BLACK.mix(alpha).stroke_width(9),
                    )))
                    .map_err(draw_err)?;
            }
        }
    }
    if let (Some(&base), Some(&tip)) = (p.first(), p.last()) {
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(base)
                    + Rectangle::new([(-7, -7), (7, 7)], BLACK.mix(alpha).filled()),
            ))
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(Circle::new(
                tip,
                4,
                arm.color.mix(alpha).filled(),
            )))
            .map_err(draw_err)?;
    }
    Ok(())
}
