//! Figures of a **nullspace** study with plotters, each a [`Figure`] drawn on any plotters
//! backend and written as PNG and SVG, atomically; the animations (GIF); and the
//! self-contained HTML report, so the library, the command line and the Python package
//! write the same files.
//!
//! | file | figure |
//! |---|---|
//! | `torus.rs` | [`TorusFigure`]: a map of two joints (Figs. 2–3) |
//! | `trajectories.rs` | [`TrajectoryFigure`]: joint trajectories, a panel per run (Fig. 4) |
//! | `task_space.rs` | [`TaskSpaceFigure`]: the desired path and the tip's paths |
//! | `surface.rs` | [`SurfaceFigure`]: an r = 2 manifold in two coordinates, coloured by H |
//! | `arms.rs` | [`ArmsFigure`]: the arm at each critical point, small multiples |
//! | `motion.rs` | [`Motion`]: the runs animated (GIF), a panel each |
//! | `objective.rs` | [`ObjectiveFigure`]: a design objective over one or two variables, with an optimiser's trace |
//! | `study.rs` | all of them for a [`Study`](nullspace_analysis::Study) |
//! | `report.rs` | [`report::html`]: the study as one self-contained page |

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod arms;
mod labels;
mod motion;
mod objective;
pub mod report;
mod study;
mod surface;
mod task_space;
mod torus;
mod trajectories;

pub use arms::{ArmPanel, ArmsFigure};
pub use labels::{PixelBox, Placed, TextLayout, emptiest_corner, place_labels};
pub use motion::{Motion, MotionRun};
pub use objective::ObjectiveFigure;
/// Colours of curves and markers.
pub use plotters::style::RGBColor;
pub use study::StudyFigures;
pub use surface::SurfaceFigure;
pub use task_space::{ArmDrawing, TaskPath, TaskSpaceFigure, write_task_paths};
pub use torus::{CurveSet, Marker, TorusFigure};
pub use trajectories::{TrajectoryFigure, TrajectoryPanel, write_trajectories};

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use thiserror::Error;

/// Why a figure was not written.
///
/// # Example
/// ```
/// use nullspace_plot::{PlotError, write_task_paths};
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
    /// A figure the report embeds could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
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
pub(crate) fn ensure_font() -> Result<(), PlotError> {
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

pub(crate) fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

/// One colour per joint (or run), cycled: the same order in every figure.
pub(crate) const JOINT_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// The colour of a critical point's class, the same in every figure: maxima green,
/// saddles orange, minima red, degenerate points grey.
///
/// # Example
/// ```
/// use nullspace_runtime::Extremum;
/// use nullspace_plot::{RGBColor, class_color};
/// assert_eq!(class_color(Extremum::Maximum), RGBColor(44, 160, 44));
/// assert_ne!(class_color(Extremum::Saddle), class_color(Extremum::Minimum));
/// ```
pub fn class_color(kind: nullspace_runtime::Extremum) -> RGBColor {
    match kind {
        nullspace_runtime::Extremum::Maximum => RGBColor(44, 160, 44),
        nullspace_runtime::Extremum::Saddle => RGBColor(255, 127, 14),
        nullspace_runtime::Extremum::Minimum => RGBColor(214, 39, 40),
        _ => RGBColor(127, 127, 127),
    }
}

/// A figure: its size and how it draws itself on any plotters backend, so that one
/// description gives both the PNG and the SVG.
///
/// # Example
/// ```
/// use nullspace_plot::{Figure, TorusFigure};
/// let dir = std::env::temp_dir().join(format!("nullspace-doc-figure-{}", std::process::id()));
/// let fig = TorusFigure { title: "empty".into(), axes: ("a".into(), "b".into()), shade: None, curves: vec![], markers: vec![] };
/// let files = fig.write(&dir, "empty").unwrap();
/// assert_eq!(files, [dir.join("empty.png"), dir.join("empty.svg")]);
/// assert!(std::fs::read_to_string(&files[1]).unwrap().starts_with("<svg"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);

    /// Draws the figure on `root`.
    ///
    /// # Errors
    /// [`PlotError::Draw`] if the backend fails.
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static;

    /// Writes `dir/stem.png` and `dir/stem.svg` (each whole or not at all); returns their paths.
    ///
    /// # Errors
    /// [`PlotError`] if no font is found, drawing fails or the files cannot be written.
    fn write(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError>
    where
        Self: Sized,
    {
        ensure_font()?;
        std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        let size = self.size();
        let mut out = Vec::new();
        for ext in ["png", "svg"] {
            let path = dir.join(format!("{stem}.{ext}"));
            let io_error = |source| PlotError::Io {
                path: path.display().to_string(),
                source,
            };
            nullspace_runtime::io::write_atomic_with(
                &path,
                |tmp| {
                    if ext == "png" {
                        self.draw(BitMapBackend::new(tmp, size).into_drawing_area())
                    } else {
                        self.draw(SVGBackend::new(tmp, size).into_drawing_area())
                    }
                },
                io_error,
            )?;
            out.push(path);
        }
        Ok(out)
    }
}
