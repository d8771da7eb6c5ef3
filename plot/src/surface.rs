//! A 2-dimensional self-motion manifold drawn in two of its coordinates, coloured by H:
//! the mesh's triangles rasterised on a grid, each cell showing the largest H over the
//! sheets above it, with the critical points marked by class.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::labels::{PixelBox, TextLayout, draw_markers, in_memory};
use super::torus::torus_chart;
use super::{Figure, Marker, PlotError, RGBColor, draw_err};

/// Width of the chart, left of the colour bar.
const MAIN: u32 = 900;

/// Cells per axis of the binned surface.
const BINS: usize = 160;

/// A surface seen from above one coordinate plane.
///
/// # Example
/// ```
/// use nullspace_plot::{Figure, SurfaceFigure};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-surface-{}", std::process::id()));
/// let points = [(0.0, 0.0, 1.0), (1.0, 0.5, 2.0), (0.0, 1.0, 1.5)];
/// let fig = SurfaceFigure {
///     title: "one triangle".into(),
///     axes: ("θ2".into(), "θ3".into()),
///     points: &points,
///     triangles: &[[0, 1, 2]],
///     markers: vec![],
///     legend: vec![],
/// };
/// let files = fig.write(&dir, "surface").unwrap();
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("one triangle"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub struct SurfaceFigure<'a> {
    /// Title.
    pub title: String,
    /// Axis names.
    pub axes: (String, String),
    /// (θ_a, θ_b, H) of the vertices, angles in (−π, π].
    pub points: &'a [(f64, f64, f64)],
    /// Triangles by vertex index (a triangle across the seam is drawn on both sides).
    pub triangles: &'a [[usize; 3]],
    /// Points marked on top, with their classes' colours.
    pub markers: Vec<Marker>,
    /// Legend entries: a name and its marker colour.
    pub legend: Vec<(String, RGBColor)>,
}

/// A perceptually ordered ramp (viridis at five stops), t in [0, 1].
pub(crate) fn ramp(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl Figure for SurfaceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.render(root).map(|_| ())
    }
}

impl SurfaceFigure<'_> {
    /// Where the text goes, as drawn (into a throwaway buffer): see
    /// [`TorusFigure::text_layout`](super::TorusFigure::text_layout).
    ///
    /// # Errors
    /// [`PlotError`] if no font is found or drawing fails.
    pub fn text_layout(&self) -> Result<TextLayout, PlotError> {
        in_memory(self.size(), |root| self.render(root))
    }

    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
    ) -> Result<TextLayout, PlotError>
    where
        DB::ErrorType: 'static,
    {
        use std::f64::consts::PI;
        root.fill(&WHITE).map_err(draw_err)?;
        let (main, bar) = root.split_horizontally(MAIN);
        let finite = self.points.iter().map(|p| p.2).filter(|h| h.is_finite());
        let lo = finite.clone().fold(f64::INFINITY, f64::min);
        let hi = finite.fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo < hi {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let (mut chart, area) = torus_chart(&main, (&self.title, 22), &self.axes)?;
        let step = 2.0 * PI / BINS as f64;
        let cell = |v: f64| (((v + PI) / step).floor().max(0.0) as usize).min(BINS - 1);
        let mut top = vec![f64::NEG_INFINITY; BINS * BINS];
        // The bins' coordinate on the circle, [−π, π): half-open like the bins, so that
        // every sample lands in one without clamping. Configurations wrap to (−π, π]
        // (`nullspace_analysis::wrap`); this is the histogram's convention, not theirs.
        let wrap = |v: f64| (v + PI).rem_euclid(2.0 * PI) - PI;
        // barycentric samples finer than a bin, with H interpolated; the corners are
        // unwrapped next to the first so a triangle across the seam stays small
        const K: usize = 8;
        for t in self.triangles {
            let p = t.map(|v| self.points[v]);
            let near = |x: f64, x0: f64| x0 + wrap(x - x0);
            let c = [
                p[0],
                (near(p[1].0, p[0].0), near(p[1].1, p[0].1), p[1].2),
                (near(p[2].0, p[0].0), near(p[2].1, p[0].1), p[2].2),
            ];
            for i in 0..=K {
                for j in 0..=K - i {
                    let (u, v) = (i as f64 / K as f64, j as f64 / K as f64);
                    let w = 1.0 - u - v;
                    let a = w * c[0].0 + u * c[1].0 + v * c[2].0;
                    let b = w * c[0].1 + u * c[1].1 + v * c[2].1;
                    let h = w * c[0].2 + u * c[1].2 + v * c[2].2;
                    if h.is_finite() {
                        let k = cell(wrap(b)) * BINS + cell(wrap(a));
                        top[k] = top[k].max(h);
                    }
                }
            }
        }
        let rects = top
            .iter()
            .enumerate()
            .filter(|(_, h)| h.is_finite())
            .map(|(k, &h)| {
                let (i, j) = (k % BINS, k / BINS);
                let (x0, y0) = (-PI + step * i as f64, -PI + step * j as f64);
                Rectangle::new(
                    [(x0, y0), (x0 + step, y0 + step)],
                    ramp((h - lo) / (hi - lo)).filled(),
                )
            });
        chart.draw_series(rects).map_err(draw_err)?;
        // the legend sits in the lower left corner; labels keep clear of it
        let font = ("sans-serif", 15).into_text_style(&main);
        let widest = self
            .legend
            .iter()
            .filter_map(|(n, _)| main.estimate_text_size(n, &font).ok())
            .map(|(w, _)| w as i32)
            .max()
            .unwrap_or(0);
        let h = 22 * self.legend.len() as i32 + 12;
        let legend = (!self.legend.is_empty()).then_some(PixelBox {
            left: area.left + 10,
            top: area.bottom - 10 - h,
            right: area.left + 10 + widest + 45,
            bottom: area.bottom - 10,
        });
        let points: Vec<(i32, i32)> = self
            .markers
            .iter()
            .map(|m| chart.backend_coord(&m.at))
            .collect();
        let obstacles: Vec<PixelBox> = legend.into_iter().collect();
        let labels = draw_markers(&main, &self.markers, &points, &area, &obstacles, 14, true)?;
        for (name, color) in &self.legend {
            let color = *color;
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(draw_err)?
                .label(name.as_str())
                .legend(move |(x, y)| Circle::new((x + 8, y), 6, color.filled()));
        }
        if !self.legend.is_empty() {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .margin(10)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(draw_err)?;
        }
        // the colour bar: H from lo (bottom) to hi (top)
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(60)
            .margin_right(45)
            .y_label_area_size(0)
            .right_y_label_area_size(40)
            .caption("H", ("sans-serif", 18))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_err)?;
        scale
            .configure_mesh()
            .disable_x_axis()
            .disable_x_mesh()
            .disable_y_mesh()
            .y_labels(6)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(draw_err)?;
        let n = 100;
        scale
            .draw_series((0..n).map(|k| {
                let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
                Rectangle::new(
                    [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                    ramp(a).filled(),
                )
            }))
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
        // the title is centred over the chart, left of the colour bar
        TextLayout::of(&root, MAIN, (&self.title, 22), area, labels, legend)
    }
}

#[cfg(test)]
mod tests {
    use super::ramp;

    #[test]
    fn the_ramp_runs_from_dark_to_light() {
        let luma =
            |c: super::RGBColor| 0.3 * f64::from(c.0) + 0.6 * f64::from(c.1) + 0.1 * f64::from(c.2);
        let l: Vec<f64> = (0..=10).map(|k| luma(ramp(f64::from(k) / 10.0))).collect();
        assert!(l.windows(2).all(|w| w[1] > w[0]), "{l:?}");
        assert_eq!(ramp(-1.0), ramp(0.0));
        assert_eq!(ramp(2.0), ramp(1.0));
    }
}
