//! Small multiples of the arm: one panel per critical point, the arm at that posture over
//! the desired path, the tip's path of the run from it and, where the run stopped early,
//! the arm there, faded. Every panel shares one scale, so postures compare at a glance.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::task_space::draw_arm;
use super::{ArmDrawing, Figure, PlotError, draw_err};

/// One panel: its title, the arms (start solid, stop faded) and the tip's path.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, JointKind};
/// use nullspace_plot::{ArmDrawing, ArmPanel, RGBColor};
/// let start = ArmDrawing { frames: DhArm::paper().frames(&[0.0; 3].into()), kinds: vec![JointKind::Revolute; 3], color: RGBColor(44, 160, 44), faded: false };
/// let panel = ArmPanel { title: "#0 maximum".into(), note: "completed".into(), arms: vec![start], tip: vec![] };
/// assert_eq!(panel.arms[0].frames.len(), 4);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPanel {
    /// Title: which point, its class and H.
    pub title: String,
    /// A note in the panel's lower left corner: how its run ended.
    pub note: String,
    /// The arm at the start and, if the run stopped early, where it stopped.
    pub arms: Vec<ArmDrawing>,
    /// The tip's path of the run.
    pub tip: Vec<(f64, f64)>,
}

/// A grid of [`ArmPanel`]s over one desired path.
///
/// # Example
/// ```
/// use nullspace_plot::{ArmsFigure, Figure};
/// let fig = ArmsFigure { title: "arms".into(), desired: &[(2.0, 0.0)], panels: &[], columns: 4 };
/// assert_eq!(fig.size(), (1040, 330));
/// ```
pub struct ArmsFigure<'a> {
    /// Title over the grid.
    pub title: String,
    /// The desired path, drawn faintly in every panel.
    pub desired: &'a [(f64, f64)],
    /// The panels, row by row.
    pub panels: &'a [ArmPanel],
    /// Panels per row.
    pub columns: usize,
}

/// Side of one panel in pixels.
const PANEL: u32 = 260;
/// Height of the title strip.
const HEADER: u32 = 70;

impl ArmsFigure<'_> {
    fn rows(&self) -> usize {
        grid_rows(self.panels.len(), self.columns)
    }
}

/// Rows of a grid of `count` panels, `columns` to a row (at least one).
pub(crate) fn grid_rows(count: usize, columns: usize) -> usize {
    count.div_ceil(columns.max(1)).max(1)
}

/// The square window (centre, half its side) that holds every point with a 10 % margin:
/// one scale for every panel of a grid, so postures compare at a glance.
pub(crate) fn square_window(points: impl Iterator<Item = (f64, f64)>) -> ([f64; 2], f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (x, y) in points {
        lo = [lo[0].min(x), lo[1].min(y)];
        hi = [hi[0].max(x), hi[1].max(y)];
    }
    let half = 0.55 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    ([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0], half)
}

impl Figure for ArmsFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let columns = self.columns.max(1) as u32;
        (columns * PANEL, HEADER + self.rows() as u32 * PANEL)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(draw_err)?;
        let (header, body) = root.split_vertically(HEADER);
        header
            .titled(&self.title, ("sans-serif", 22))
            .map_err(draw_err)?;
        // one square window holding every arm, path and tip of every panel
        let points = self
            .desired
            .iter()
            .copied()
            .chain(self.panels.iter().flat_map(|p| {
                p.tip.iter().copied().chain(
                    p.arms
                        .iter()
                        .flat_map(|a| a.frames.iter().map(|f| (f[0], f[1]))),
                )
            }));
        let (centre, half) = square_window(points);
        let cells = body.split_evenly((self.rows(), self.columns.max(1)));
        for (panel, area) in self.panels.iter().zip(cells) {
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, ("sans-serif", 15))
                .margin(8)
                .build_cartesian_2d(
                    (centre[0] - half)..(centre[0] + half),
                    (centre[1] - half)..(centre[1] + half),
                )
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .disable_axes()
                .draw()
                .map_err(draw_err)?;
            area.draw(&Rectangle::new(
                [(0, 0), (PANEL as i32 - 1, PANEL as i32 - 1)],
                BLACK.mix(0.15).stroke_width(1),
            ))
            .map_err(draw_err)?;
            chart
                .draw_series(LineSeries::new(
                    self.desired.iter().copied(),
                    BLACK.mix(0.25).stroke_width(3),
                ))
                .map_err(draw_err)?;
            for arm in &panel.arms {
                draw_arm(&mut chart, arm)?;
            }
            area.draw(&Text::new(
                panel.note.clone(),
                (10, PANEL as i32 - 24),
                ("sans-serif", 14),
            ))
            .map_err(draw_err)?;
            if let Some(color) = panel.arms.first().map(|a| a.color) {
                chart
                    .draw_series(LineSeries::new(
                        panel.tip.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
            }
        }
        root.present().map_err(draw_err)
    }
}
