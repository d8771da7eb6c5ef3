//! Joint trajectories θ_k(t), one panel per run (Fig. 4).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, JOINT_COLORS, PlotError, draw_err};

/// One panel of joint trajectories: θ_k(t) for every joint, with the stop marked.
///
/// # Example
/// ```
/// use nullspace_plot::{TrajectoryPanel, write_trajectories};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-panel-{}", std::process::id()));
/// let samples = vec![(0.0, vec![0.1, 0.2, 0.3]), (1.0, vec![0.2, 0.1, 0.0])];
/// let p = TrajectoryPanel { title: "start #0: completed".into(), samples, singular_stop: false };
/// let files = write_trajectories(&[p], 3, &dir, "panel").unwrap();
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("start #0: completed"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryPanel {
    /// Panel title (the start and how the run ended).
    pub title: String,
    /// (t, θ) samples, θ wrapped or not as the caller prefers.
    pub samples: Vec<(f64, Vec<f64>)>,
    /// Whether the run ended at a singularity (marked with a cross).
    pub singular_stop: bool,
}

/// Fig. 4: a grid of trajectory panels, `columns` wide.
///
/// # Example
/// ```
/// use nullspace_plot::{Figure, TrajectoryFigure, TrajectoryPanel};
/// let panel = TrajectoryPanel { title: "a".into(), samples: vec![(0.0, vec![0.0])], singular_stop: true };
/// let panels = vec![panel; 4];
/// // four panels, three a row: two rows
/// assert_eq!(TrajectoryFigure { panels: &panels, columns: 3 }.size(), (1260, 670));
/// ```
pub struct TrajectoryFigure<'a> {
    /// The panels, row by row.
    pub panels: &'a [TrajectoryPanel],
    /// Panels per row.
    pub columns: usize,
}

impl Figure for TrajectoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(self.columns.max(1));
        (
            420 * self.columns.max(1) as u32,
            LEGEND_STRIP + 320 * rows.max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw_trajectories(root, self.panels, self.columns)
    }
}

/// Writes a [`TrajectoryFigure`].
///
/// # Errors
/// As [`Figure::write`].
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
/// use nullspace_plot::{TrajectoryPanel, write_trajectories};
/// let panel = TrajectoryPanel { title: "ramp".into(), samples: vec![(0.0, vec![0.0]), (1.0, vec![1.0])], singular_stop: false };
/// let files = write_trajectories(&[panel], 1, &dir, "ramp").unwrap();
/// assert!(files[0].extension().unwrap() == "png");
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_trajectories(
    panels: &[TrajectoryPanel],
    columns: usize,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, PlotError> {
    TrajectoryFigure { panels, columns }.write(dir, stem)
}

/// Height of the legend strip above the panels.
const LEGEND_STRIP: u32 = 30;

fn draw_trajectories<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[TrajectoryPanel],
    columns: usize,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let rows = panels.len().div_ceil(columns.max(1));
    // one legend for every panel, in a strip above them, so none covers a curve
    let (strip, root) = root.split_vertically(LEGEND_STRIP);
    let joints = panels
        .first()
        .and_then(|p| p.samples.first())
        .map_or(0, |s| s.1.len());
    for k in 0..joints {
        let color = JOINT_COLORS[k % JOINT_COLORS.len()];
        let x = 20 + 90 * k as i32;
        strip
            .draw(&PathElement::new(
                vec![(x, 15), (x + 24, 15)],
                color.stroke_width(3),
            ))
            .map_err(draw_err)?;
        strip
            .draw(&Text::new(
                format!("θ{}", k + 1),
                (x + 30, 7),
                ("sans-serif", 15),
            ))
            .map_err(draw_err)?;
    }
    let areas = root.split_evenly((rows.max(1), columns.max(1)));
    for (panel, area) in panels.iter().zip(areas) {
        let lo = panel
            .samples
            .iter()
            .flat_map(|s| s.1.iter().copied())
            .fold(f64::INFINITY, f64::min)
            .min(-3.2);
        let hi = panel
            .samples
            .iter()
            .flat_map(|s| s.1.iter().copied())
            .fold(f64::NEG_INFINITY, f64::max)
            .max(3.2);
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("t")
            .y_desc("θ [rad]")
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(draw_err)?;
        let joints = panel.samples.first().map_or(0, |s| s.1.len());
        for k in 0..joints {
            let color = JOINT_COLORS[k % JOINT_COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    panel.samples.iter().map(|s| (s.0, s.1[k])),
                    color.stroke_width(2),
                ))
                .map_err(draw_err)?;
            if panel.singular_stop
                && let Some(last) = panel.samples.last()
            {
                chart
                    .draw_series(std::iter::once(Cross::new(
                        (last.0, last.1[k]),
                        6,
                        BLACK.stroke_width(2),
                    )))
                    .map_err(draw_err)?;
            }
        }
    }
    root.present().map_err(draw_err)
}
