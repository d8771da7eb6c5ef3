//! A map of the θ_a–θ_b torus (Figs. 2–3): shaded cells, curves and labelled points.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::labels::{PixelBox, TextLayout, draw_markers, emptiest_corner, in_memory};
use super::{Figure, PlotError, RGBColor, draw_err};
use nullspace_analysis::Curve;

/// A family of curves drawn in one style.
///
/// # Example
/// ```
/// use nullspace_analysis::Curve;
/// use nullspace_plot::{CurveSet, Figure, RGBColor, TorusFigure};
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
/// use nullspace_plot::{Figure, Marker, RGBColor, TorusFigure};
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
/// use nullspace_analysis::Curve;
/// use nullspace_plot::{CurveSet, Figure, RGBColor, TorusFigure};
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

/// Font sizes.
const TITLE: u32 = 24;
const LABEL: u32 = 15;
const LEGEND: u32 = 15;

impl TorusFigure<'_> {
    /// The title's font size: 24 px, less if the title would not fit the width.
    fn title_size<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> u32 {
        let width = root.dim_in_pixel().0.saturating_sub(30);
        (12..=TITLE)
            .rev()
            .find(|&px| {
                root.estimate_text_size(&self.title, &("sans-serif", px).into_text_style(root))
                    .is_ok_and(|(w, _)| w <= width)
            })
            .unwrap_or(12)
    }

    /// Where the text of this figure goes, as [`Figure::draw`] places it (drawn into a
    /// throwaway buffer): what a test checks for clipping and overlaps.
    ///
    /// # Errors
    /// [`PlotError`] if no font is found or the layout cannot be computed.
    ///
    /// # Example
    /// ```
    /// use nullspace_plot::{Marker, RGBColor, TorusFigure};
    /// let markers = (0..6).map(|k| Marker { at: (3.1, -0.1 + 0.02 * k as f64), label: format!("#{k} maximum"), color: RGBColor(0, 0, 0) }).collect();
    /// let fig = TorusFigure { title: "crowded at the edge".into(), axes: ("a".into(), "b".into()), shade: None, curves: vec![], markers };
    /// let l = fig.text_layout().unwrap();
    /// assert!(l.labels.iter().all(|p| p.bounds.inside(&l.figure)));
    /// for (i, a) in l.labels.iter().enumerate() {
    ///     assert!(l.labels[i + 1..].iter().all(|b| !a.bounds.overlaps(&b.bounds)));
    /// }
    /// ```
    pub fn text_layout(&self) -> Result<TextLayout, PlotError> {
        in_memory(self.size(), |root| self.render(root))
    }

    /// Draws the figure and returns where its text went.
    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
    ) -> Result<TextLayout, PlotError>
    where
        DB::ErrorType: 'static,
    {
        use std::f64::consts::PI;
        root.fill(&WHITE).map_err(draw_err)?;
        let title_px = self.title_size(&root);
        let (mut chart, area) = torus_chart(&root, (&self.title, title_px), &self.axes)?;
        let mut legend_entries: Vec<String> = Vec::new();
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
            legend_entries.push(label.clone());
        }
        // the data in pixels: where a legend would hide something
        let mut data: Vec<(i32, i32)> = Vec::new();
        for set in &self.curves {
            let style = ShapeStyle::from(&set.color).stroke_width(2);
            let mut first = true;
            for c in set.curves {
                data.extend(c.points.iter().map(|p| chart.backend_coord(p)));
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
                    legend_entries.push(set.label.clone());
                    first = false;
                }
            }
        }
        let points: Vec<(i32, i32)> = self
            .markers
            .iter()
            .map(|m| chart.backend_coord(&m.at))
            .collect();
        data.extend(&points);
        // the legend where it covers the fewest data points
        let legend_font = ("sans-serif", LEGEND).into_text_style(&root);
        let legend = (!legend_entries.is_empty()).then(|| {
            let widest = legend_entries
                .iter()
                .filter_map(|e| root.estimate_text_size(e, &legend_font).ok())
                .map(|(w, _)| w)
                .max()
                .unwrap_or(0);
            let size = (widest + 45, 22 * legend_entries.len() as u32 + 12);
            let inner = PixelBox {
                left: area.left + 10,
                top: area.top + 10,
                right: area.right - 10,
                bottom: area.bottom - 10,
            };
            let corner = emptiest_corner(&data, size, &inner);
            let (w, h) = (size.0 as i32, size.1 as i32);
            let (left, top) = [
                (inner.left, inner.top),
                (inner.right - w, inner.top),
                (inner.left, inner.bottom - h),
                (inner.right - w, inner.bottom - h),
            ][corner];
            (
                corner,
                PixelBox {
                    left,
                    top,
                    right: left + w,
                    bottom: top + h,
                },
            )
        });
        let obstacles: Vec<PixelBox> = legend.iter().map(|l| l.1).collect();
        let labels = draw_markers(
            &root,
            &self.markers,
            &points,
            &area,
            &obstacles,
            LABEL,
            false,
        )?;
        if let Some((corner, _)) = legend {
            let position = match corner {
                0 => SeriesLabelPosition::UpperLeft,
                1 => SeriesLabelPosition::UpperRight,
                2 => SeriesLabelPosition::LowerLeft,
                _ => SeriesLabelPosition::LowerRight,
            };
            chart
                .configure_series_labels()
                .position(position)
                .margin(10)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", LEGEND))
                .draw()
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
        let caption = root.dim_in_pixel().0;
        TextLayout::of(
            &root,
            caption,
            (&self.title, title_px),
            area,
            labels,
            legend.map(|l| l.1),
        )
    }
}

/// A chart of the θ_a–θ_b torus.
pub(crate) type TorusChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart every torus figure draws on: (−π, π]² with its title (text, font size) and
/// axis names, and its plotting area in pixels.
pub(crate) fn torus_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    (title, px): (&str, u32),
    axes: &(String, String),
) -> Result<(TorusChart<'a, DB>, PixelBox), PlotError>
where
    DB::ErrorType: 'static,
{
    use std::f64::consts::PI;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", px))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(-PI..PI, -PI..PI)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(&axes.0)
        .y_desc(&axes.1)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(draw_err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = PixelBox {
        left: xr.start,
        top: yr.start,
        right: xr.end,
        bottom: yr.end,
    };
    Ok((chart, area))
}

impl Figure for TorusFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.render(root).map(|_| ())
    }
}
