//! The motion animated: a GIF whose panels are tracking runs, each showing the arm
//! following the desired path with the tip's trace so far; one clock for all, and a run
//! that stops early freezes there with its outcome written in red.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::arms::{grid_rows, square_window};
use super::task_space::draw_arm;
use super::{ArmDrawing, PlotError, RGBColor, draw_err, ensure_font};
use nullspace_runtime::JointKind;

/// One run to animate: the arm's frames at each recorded time, and how it ended.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, JointKind};
/// use nullspace_plot::{MotionRun, RGBColor};
/// let arm = DhArm::paper();
/// let samples = (0..=10).map(|k| (k as f64 / 10.0, arm.frames(&[0.1 * k as f64, 1.0, -0.5].into()))).collect();
/// let run = MotionRun { title: "#0".into(), samples, kinds: vec![JointKind::Revolute; 3], color: RGBColor(44, 160, 44), stop: None };
/// assert_eq!(run.at(0.55).len(), 4);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct MotionRun {
    /// Panel title.
    pub title: String,
    /// (t, frames) in increasing t: base, link ends, tip.
    pub samples: Vec<(f64, Vec<[f64; 2]>)>,
    /// Joint kinds, base to tip.
    pub kinds: Vec<JointKind>,
    /// Colour of the arm and the trace.
    pub color: RGBColor,
    /// The outcome, if the run stopped before the path's end.
    pub stop: Option<String>,
}

impl MotionRun {
    /// The frames at the last sample not after `t` (the last one once the run has ended).
    pub fn at(&self, t: f64) -> &[[f64; 2]] {
        let k = self.samples.partition_point(|s| s.0 <= t).max(1) - 1;
        self.samples.get(k).map_or(&[], |s| s.1.as_slice())
    }

    fn ended_by(&self, t: f64) -> bool {
        self.samples.last().is_some_and(|s| s.0 < t)
    }
}

/// A grid of runs animated together over one desired path.
///
/// # Example
/// ```
/// use nullspace_plot::Motion;
/// let m = Motion { title: "runs".into(), desired: &[(2.0, 0.0)], runs: &[], columns: 3, frames: 10, duration: 1.0 };
/// assert_eq!(m.size(), (660, 260));
/// ```
pub struct Motion<'a> {
    /// Title; the clock follows it.
    pub title: String,
    /// The desired path, drawn faintly in every panel.
    pub desired: &'a [(f64, f64)],
    /// The runs, row by row.
    pub runs: &'a [MotionRun],
    /// Panels per row.
    pub columns: usize,
    /// Frames over the task's duration.
    pub frames: usize,
    /// The task's duration (the clock's end).
    pub duration: f64,
}

/// Side of one panel in pixels.
const PANEL: u32 = 220;
/// Height of the title strip.
const HEADER: u32 = 40;

impl Motion<'_> {
    fn rows(&self) -> usize {
        grid_rows(self.runs.len(), self.columns)
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        let columns = self.columns.max(1) as u32;
        (columns * PANEL, HEADER + self.rows() as u32 * PANEL)
    }

    /// Writes the GIF (whole or not at all), 80 ms a frame, the last frame held twice.
    ///
    /// # Errors
    /// [`PlotError`] if no font is found, drawing fails or the file cannot be written.
    pub fn write_gif(&self, path: &Path) -> Result<(), PlotError> {
        ensure_font()?;
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        let io_error = |source| PlotError::Io {
            path: path.display().to_string(),
            source,
        };
        nullspace_runtime::io::write_atomic_with(
            path,
            |tmp| {
                let root = BitMapBackend::gif(tmp, self.size(), 80)
                    .map_err(draw_err)?
                    .into_drawing_area();
                let (frames, window) = (self.frames.max(2), self.window());
                for k in 0..=frames + 1 {
                    let t = self.duration * (k.min(frames) as f64) / frames as f64;
                    self.draw_frame(&root, t, window)?;
                }
                Ok(())
            },
            io_error,
        )
    }

    /// Writes one frame, at time `t`, as a PNG (whole or not at all): a still of the motion.
    ///
    /// # Errors
    /// As [`Motion::write_gif`].
    pub fn write_still(&self, path: &Path, t: f64) -> Result<(), PlotError> {
        ensure_font()?;
        let io_error = |source| PlotError::Io {
            path: path.display().to_string(),
            source,
        };
        nullspace_runtime::io::write_atomic_with(
            path,
            |tmp| {
                let root = BitMapBackend::new(tmp, self.size()).into_drawing_area();
                self.draw_frame(&root, t, self.window())
            },
            io_error,
        )
    }

    /// One window for every frame and panel, from every recorded posture.
    fn window(&self) -> ([f64; 2], f64) {
        let postures = self.runs.iter().flat_map(|r| {
            r.samples
                .iter()
                .flat_map(|s| s.1.iter().map(|f| (f[0], f[1])))
        });
        square_window(self.desired.iter().copied().chain(postures))
    }

    fn draw_frame<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        t: f64,
        window: ([f64; 2], f64),
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(draw_err)?;
        let (header, body) = root.split_vertically(HEADER);
        header
            .titled(&format!("{}   t = {t:.2}", self.title), ("sans-serif", 18))
            .map_err(draw_err)?;
        let (c, half) = window;
        let cells = body.split_evenly((self.rows(), self.columns.max(1)));
        for (run, area) in self.runs.iter().zip(cells) {
            let mut chart = ChartBuilder::on(&area)
                .caption(&run.title, ("sans-serif", 13))
                .margin(6)
                .build_cartesian_2d((c[0] - half)..(c[0] + half), (c[1] - half)..(c[1] + half))
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .disable_axes()
                .draw()
                .map_err(draw_err)?;
            chart
                .draw_series(LineSeries::new(
                    self.desired.iter().copied(),
                    BLACK.mix(0.25).stroke_width(3),
                ))
                .map_err(draw_err)?;
            let trace: Vec<(f64, f64)> = run
                .samples
                .iter()
                .take_while(|s| s.0 <= t)
                .filter_map(|s| s.1.last().map(|p| (p[0], p[1])))
                .collect();
            chart
                .draw_series(LineSeries::new(trace, run.color.stroke_width(2)))
                .map_err(draw_err)?;
            let arm = ArmDrawing {
                frames: run.at(t).to_vec(),
                kinds: run.kinds.clone(),
                color: run.color,
                faded: false,
            };
            if arm.frames.len() == arm.kinds.len() + 1 {
                draw_arm(&mut chart, &arm)?;
            }
            if let Some(stop) = run.stop.as_ref().filter(|_| run.ended_by(t)) {
                area.draw(&Text::new(
                    format!("stopped: {stop}"),
                    (8, PANEL as i32 - 22),
                    ("sans-serif", 13).into_font().color(&RGBColor(214, 39, 40)),
                ))
                .map_err(draw_err)?;
            }
        }
        root.present().map_err(draw_err)
    }
}
