//! [`ObjectiveFigure`]: a design objective over one or two variables (from a sweep of
//! it), with the designs an optimiser evaluated drawn on it and its optimum marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::surface::ramp;
use crate::{Figure, PlotError, draw_err};

/// The objective over a grid of designs, the search's trace and its optimum.
///
/// # Example
/// ```
/// use nullspace_plot::{Figure, ObjectiveFigure};
/// let values = [0.1, 0.2, 0.3, 0.4]; // 2 × 2, rows along the second variable
/// let f = ObjectiveFigure {
///     names: ("a2".into(), Some("a3".into())), x: (1.0, 2.0), y: (1.0, 2.0), grid: 2,
///     values: &values, floor: -2.0, trace: &[(1.2, 1.4)], best: (1.2, 1.4), title: "two_stage_margin".into(),
/// };
/// let dir = std::env::temp_dir().join(format!("nullspace-objective-{}", std::process::id()));
/// assert_eq!(f.write(&dir, "objective").unwrap().len(), 2);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Clone, Debug)]
pub struct ObjectiveFigure<'a> {
    /// The variables' names; the second `None` for one variable (a curve, not a map).
    pub names: (String, Option<String>),
    /// The first variable's bounds.
    pub x: (f64, f64),
    /// The second variable's bounds (ignored for one variable).
    pub y: (f64, f64),
    /// Points per variable.
    pub grid: usize,
    /// The objective at the grid's points, row-major with the first variable fastest
    /// (`grid` values for one variable).
    pub values: &'a [f64],
    /// Values at or below this are penalties (infeasible designs), drawn grey.
    pub floor: f64,
    /// The designs evaluated, in the first two variables (for one, `(x, objective)`).
    pub trace: &'a [(f64, f64)],
    /// The optimum, as the trace's points are.
    pub best: (f64, f64),
    /// The objective as written.
    pub title: String,
}

impl Figure for ObjectiveFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 750)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(draw_err)?;
        let feasible: Vec<f64> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite() && *v > self.floor)
            .collect();
        let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let caption = format!(
            "{}: designs evaluated (dots), the optimum (red)",
            self.title
        );
        let Some(yname) = &self.names.1 else {
            return self.curve(root, &caption, lo, hi);
        };
        let caption =
            format!("{caption}; colour {lo:.4} (dark) to {hi:.4} (yellow), grey infeasible");
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 16))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(self.x.0..self.x.1, self.y.0..self.y.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(self.names.0.as_str())
            .y_desc(yname.as_str())
            .draw()
            .map_err(draw_err)?;
        let g = self.grid.max(2);
        let (dx, dy) = (
            (self.x.1 - self.x.0) / (g - 1) as f64,
            (self.y.1 - self.y.0) / (g - 1) as f64,
        );
        let cells = self.values.iter().enumerate().map(|(k, &v)| {
            let (i, j) = ((k % g) as f64, (k / g) as f64);
            let (x, y) = (self.x.0 + i * dx, self.y.0 + j * dy);
            let color = if v.is_finite() && v > self.floor {
                ramp(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 })
            } else {
                RGBColor(200, 200, 200)
            };
            Rectangle::new(
                [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                color.filled(),
            )
        });
        chart.draw_series(cells).map_err(draw_err)?;
        chart
            .draw_series(
                self.trace
                    .iter()
                    .map(|&p| Circle::new(p, 2, BLACK.filled())),
            )
            .map_err(draw_err)?;
        chart
            .draw_series([Circle::new(self.best, 7, RED.stroke_width(3))])
            .map_err(draw_err)?;
        root.present().map_err(draw_err)
    }
}

impl ObjectiveFigure<'_> {
    /// One variable: the objective as a curve, the evaluations as dots.
    fn curve<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        caption: &str,
        lo: f64,
        hi: f64,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let shown = |v: f64| v.is_finite() && v > self.floor;
        let lo = self
            .trace
            .iter()
            .map(|p| p.1)
            .filter(|v| shown(*v))
            .fold(lo, f64::min);
        let hi = self
            .trace
            .iter()
            .map(|p| p.1)
            .filter(|v| shown(*v))
            .fold(hi, f64::max);
        let (lo, hi) = if lo < hi {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let pad = 0.05 * (hi - lo);
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(self.x.0..self.x.1, (lo - pad)..(hi + pad))
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(self.names.0.as_str())
            .y_desc(self.title.as_str())
            .draw()
            .map_err(draw_err)?;
        let g = self.grid.max(2);
        let dx = (self.x.1 - self.x.0) / (g - 1) as f64;
        let line = self
            .values
            .iter()
            .enumerate()
            .filter(|(_, v)| shown(**v))
            .map(|(i, &v)| (self.x.0 + i as f64 * dx, v));
        chart
            .draw_series(LineSeries::new(
                line,
                RGBColor(31, 119, 180).stroke_width(2),
            ))
            .map_err(draw_err)?;
        let dots = self.trace.iter().filter(|p| shown(p.1));
        chart
            .draw_series(dots.map(|&p| Circle::new(p, 3, BLACK.filled())))
            .map_err(draw_err)?;
        chart
            .draw_series([Circle::new(self.best, 7, RED.stroke_width(3))])
            .map_err(draw_err)?;
        root.present().map_err(draw_err)
    }
}
