//! Figures with plotters (feature `plot`): torus maps (Figs. 2–3), joint trajectories
//! (Fig. 4) and task-space paths, each written as PNG and SVG, atomically.

mod study;

/// Colours of curves and markers.
pub use plotters::style::RGBColor;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use thiserror::Error;

use crate::analysis::Curve;

/// Why a figure was not written.
///
/// # Example
/// ```
/// use nullspace_runtime::plot::{PlotError, write_task_paths};
/// // A directory that cannot be created: a typed error, no panic.
/// let e = write_task_paths(&[(0.0, 0.0)], &[], std::path::Path::new("/proc/no/such"), "x");
/// assert!(matches!(e, Err(PlotError::Io { .. })));
/// ```
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The font named by `NULLSPACE_FONT` could not be read or is not a TrueType font.
    #[error("no font for the labels: {reason}")]
    NoFont {
        /// Why.
        reason: String,
    },
    /// Drawing failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Writing failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// Registers the labels' font as "sans-serif" once (plotters' ab_glyph backend needs
/// one): the file named by `NULLSPACE_FONT` if set, else the embedded DejaVu Sans, so
/// figures look the same on every machine and need no system fonts.
fn ensure_font() -> Result<(), PlotError> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    let result = FONT.get_or_init(|| {
        let bytes: &'static [u8] = match std::env::var_os("NULLSPACE_FONT") {
            Some(path) => {
                let bytes = std::fs::read(&path)
                    .map_err(|e| format!("NULLSPACE_FONT={}: {e}", path.to_string_lossy()))?;
                Box::leak(bytes.into_boxed_slice())
            }
            None => dejavu::sans::regular(),
        };
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| "not a TrueType font".to_string())
    });
    result
        .clone()
        .map_err(|reason| PlotError::NoFont { reason })
}

fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

/// Draws a figure as PNG.
type DrawPng<'a> =
    &'a dyn for<'b> Fn(DrawingArea<BitMapBackend<'b>, Shift>) -> Result<(), PlotError>;
/// Draws a figure as SVG.
type DrawSvg<'a> = &'a dyn for<'b> Fn(DrawingArea<SVGBackend<'b>, Shift>) -> Result<(), PlotError>;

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

/// Renders `draw` to `dir/stem.png` and `dir/stem.svg` (each to a temporary file, then renamed).
fn write_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    png: DrawPng<'_>,
    svg: DrawSvg<'_>,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut out = Vec::new();
    for ext in ["png", "svg"] {
        let path = dir.join(format!("{stem}.{ext}"));
        let io_error = |source| PlotError::Io {
            path: path.display().to_string(),
            source,
        };
        crate::io::write_atomic_with(
            &path,
            |tmp| {
                if ext == "png" {
                    png(BitMapBackend::new(tmp, size).into_drawing_area())
                } else {
                    svg(SVGBackend::new(tmp, size).into_drawing_area())
                }
            },
            io_error,
        )?;
        out.push(path);
    }
    Ok(out)
}

/// A family of curves drawn in one style.
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::Curve;
/// use nullspace_runtime::plot::{CurveSet, RGBColor, TorusFigure};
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
/// use nullspace_runtime::plot::{Marker, RGBColor, TorusFigure};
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
/// use nullspace_runtime::plot::{CurveSet, RGBColor, TorusFigure};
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

impl TorusFigure<'_> {
    /// Writes `dir/stem.png` and `dir/stem.svg`.
    ///
    /// # Errors
    /// [`PlotError`] if no font is found, drawing fails or the files cannot be written.
    ///
    /// # Example
    /// ```
    /// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
    /// use nullspace_runtime::plot::TorusFigure;
    /// let fig = TorusFigure { title: "empty".into(), axes: ("a".into(), "b".into()), shade: None, curves: vec![], markers: vec![] };
    /// assert!(fig.write(&dir, "empty").unwrap().iter().all(|p| p.exists()));
    /// # std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn write(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        ensure_font()?;
        write_both(dir, stem, (900, 900), &|root| self.draw(root), &|root| {
            self.draw(root)
        })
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

/// One panel of joint trajectories: θ_k(t) for every joint, with the stop marked.
///
/// # Example
/// ```
/// use nullspace_runtime::plot::{TrajectoryPanel, write_trajectories};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-panel-{}", std::process::id()));
/// let samples = vec![(0.0, vec![0.1, 0.2, 0.3]), (1.0, vec![0.2, 0.1, 0.0])];
/// let p = TrajectoryPanel { title: "start #0: completed".into(), samples, singular_stop: false };
/// let files = write_trajectories(&[p], 3, &dir, "panel").unwrap();
/// assert!(std::fs::read_to_string(&files[1]).unwrap().contains("start #0: completed"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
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
/// # Errors
/// As [`TorusFigure::write`].
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-{}", std::process::id()));
/// use nullspace_runtime::plot::{TrajectoryPanel, write_trajectories};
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
    ensure_font()?;
    let rows = panels.len().div_ceil(columns.max(1));
    let size = (420 * columns as u32, 320 * rows.max(1) as u32);
    write_both(
        dir,
        stem,
        size,
        &|root| draw_trajectories(root, panels, columns),
        &|root| draw_trajectories(root, panels, columns),
    )
}

const JOINT_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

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
                .map_err(draw_err)?
                .label(format!("θ{}", k + 1))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 15, y)], color.stroke_width(2))
                });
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
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 11))
            .draw()
            .map_err(draw_err)?;
    }
    root.present().map_err(draw_err)
}

/// Task-space paths: the desired path and the end-effector path of each run.
///
/// # Errors
/// As [`TorusFigure::write`].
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
    ensure_font()?;
    write_both(
        dir,
        stem,
        (800, 800),
        &|root| draw_paths(root, desired, runs),
        &|root| draw_paths(root, desired, runs),
    )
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
        .label("desired (Eq. 18)")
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
