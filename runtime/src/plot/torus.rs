//! A map of the θ_a–θ_b torus (Figs. 2–3): shaded cells, curves and labelled points.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, PlotError, RGBColor, draw_err};
use crate::analysis::Curve;

/// A family of curves drawn in one style.
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::Curve;
/// use nullspace_runtime::plot::{CurveSet, Figure, RGBColor, TorusFigure};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-set-{}", std::process::id()));
/// let curves = vec![Curve { points: vec![(0.0, 0.0), (1.0, 1.0)] }];
/// let set = CurveSet { curves: &curves, color: RGBColor(0, 0, 0), dotted: true, label: "MCL: g = 0".into() };
/// let fig = TorusFigure { title: "t".into(), axes: ("a".into(), "b".into()), shade: None, curves: vec![set], markers: vec![] };
/// let files = fig.write(&dir, "set").unwrap();
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("MCL: g = 0")); // in the legend
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct CurveSet<'a> {
    /// The polylines.
    pub curves: &'a [Curve],
    /// Colour.
    pub color: RGBColor,
    /// Dotted instead of solid.
    pub dotted: bool,
    /// Legend entry.
    pub label: String,
}

/// A labelled point.
///
/// # Example
/// ```
/// use nullspace_runtime::plot::{Figure, Marker, RGBColor, TorusFigure};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-marker-{}", std::process::id()));
/// let m = Marker { at: (1.95, 1.35), label: "#0 global max".into(), color: RGBColor(44, 160, 44) };
/// let fig = TorusFigure { title: "t".into(), axes: ("a".into(), "b".into()), shade: None, curves: vec![], markers: vec![m] };
/// let files = fig.write(&dir, "marker").unwrap();
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("#0 global max"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct Marker {
    /// (θ_a, θ_b).
    pub at: (f64, f64),
    /// Text beside it.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
}

/// A map of the θ_a–θ_b torus: an optional shaded region, curves and labelled points.
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
/// use nullspace_runtime::analysis::Curve;
/// use nullspace_runtime::plot::{CurveSet, Figure, RGBColor, TorusFigure};
/// let curves = vec![Curve { points: vec![(-1.0, -1.0), (1.0, 1.0)] }];
/// let fig = TorusFigure {
///     title: "a diagonal".into(),
///     axes: ("θ2".into(), "θ3".into()),
///     shade: None,
///     curves: vec![CurveSet { curves: &curves, color: RGBColor(0, 0, 255), dotted: false, label: "line".into() }],
///     markers: vec![],
/// };
/// let files = fig.write(&dir, "diagonal").unwrap();
/// assert_eq!(files.len(), 2); // PNG and SVG
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct TorusFigure<'a> {
    /// Title.
    pub title: String,
    /// Axis names, e.g. `("θ2 [rad]", "θ3 [rad]")`.
    pub axes: (String, String),
    /// Grid values (row-major, θ_a fastest) whose cells are shaded where ≥ 0 (or NaN).
    pub shade: Option<(&'a [f64], usize, String)>,
    /// Curves.
    pub curves: Vec<CurveSet<'a>>,
    /// Points.
    pub markers: Vec<Marker>,
}

impl Figure for TorusFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        use std::f64::consts::PI;
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(-PI..PI, -PI..PI)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(&self.axes.0)
            .y_desc(&self.axes.1)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(draw_err)?;
        if let Some((values, n, label)) = &self.shade {
            let step = 2.0 * PI / *n as f64;
            let shaded = |i: usize, j: usize| {
                let v = values[j * n + i];
                v >= 0.0 || v.is_nan()
            };
            // one rectangle per run of shaded cells in a row keeps the SVG small
            let mut rects = Vec::new();
            for j in 0..*n {
                let mut i = 0;
                while i < *n {
                    if shaded(i, j) {
                        let start = i;
                        while i < *n && shaded(i, j) {
                            i += 1;
                        }
                        let (x0, x1) = (-PI + step * start as f64, -PI + step * i as f64);
                        let (y0, y1) = (-PI + step * j as f64, -PI + step * (j + 1) as f64);
                        rects.push(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            RGBColor(200, 200, 200).filled(),
                        ));
                    } else {
                        i += 1;
                    }
                }
            }
            chart
                .draw_series(rects)
                .map_err(draw_err)?
                .label(label.as_str())
                .legend(|(x, y)| {
                    Rectangle::new(
                        [(x, y - 5), (x + 15, y + 5)],
                        RGBColor(200, 200, 200).filled(),
                    )
                });
        }
        for set in &self.curves {
            let style = ShapeStyle::from(&set.color).stroke_width(2);
            let mut first = true;
            for c in set.curves {
                let pts = c.points.clone();
                let series = if set.dotted {
                    chart.draw_series(DashedLineSeries::new(pts, 2, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(pts, style))
                }
                .map_err(draw_err)?;
                if first && !set.label.is_empty() {
                    let color = set.color;
                    series.label(set.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                    first = false;
                }
            }
        }
        for m in &self.markers {
            let color = m.color;
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(m.at)
                        + Circle::new((0, 0), 5, color.filled())
                        + Text::new(m.label.clone(), (8, -8), ("sans-serif", 15)),
                ))
                .map_err(draw_err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(draw_err)?;
        root.present().map_err(draw_err)
    }
}
