//! Where text goes: labels beside their points without overlapping one another or
//! leaving the plotting area, legends in the emptiest corner, titles shrunk to fit. All in
//! pixels, from the embedded font's metrics, so a test can check the layout a figure drew.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Marker, PlotError, draw_err, ensure_font};

/// Where a figure put its text: the plotting area, each marker's label, the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct TextLayout {
    /// The whole drawing.
    pub figure: PixelBox,
    /// The plotting area (inside the axes).
    pub area: PixelBox,
    /// The title's box.
    pub title: PixelBox,
    /// Each marker's label, in the markers' order.
    pub labels: Vec<Placed>,
    /// The legend's box, if there is one.
    pub legend: Option<PixelBox>,
}

impl TextLayout {
    /// The layout of a figure drawn on `root` whose title (text, font size) is a chart
    /// caption centred over the `caption` pixels at its left, 15 px from the top (the
    /// charts' margin).
    pub(crate) fn of<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        caption: u32,
        (title, px): (&str, u32),
        area: PixelBox,
        labels: Vec<Placed>,
        legend: Option<PixelBox>,
    ) -> Result<Self, PlotError>
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = root.dim_in_pixel();
        let (tw, th) = root
            .estimate_text_size(title, &("sans-serif", px).into_text_style(root))
            .map_err(draw_err)?;
        let left = (caption as i32 - tw as i32) / 2;
        Ok(Self {
            figure: PixelBox {
                left: 0,
                top: 0,
                right: w as i32,
                bottom: h as i32,
            },
            area,
            title: PixelBox {
                left,
                top: 15,
                right: left + tw as i32,
                bottom: 15 + th as i32,
            },
            labels,
            legend,
        })
    }
}

/// Draws into a throwaway bitmap of `size` and returns what `draw` says: how a figure
/// reports its layout without writing a file.
pub(crate) fn in_memory<T>(
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<T, PlotError>,
) -> Result<T, PlotError> {
    ensure_font()?;
    let mut buffer = vec![0u8; (size.0 * size.1 * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area())
}

/// A box in pixels: left, top, right, bottom (right and bottom exclusive).
///
/// # Example
/// ```
/// use nullspace_plot::PixelBox;
/// let a = PixelBox { left: 0, top: 0, right: 10, bottom: 10 };
/// assert!(a.overlaps(&PixelBox { left: 9, top: 9, right: 20, bottom: 20 }));
/// assert!(!a.overlaps(&PixelBox { left: 10, top: 0, right: 20, bottom: 10 })); // touching
/// assert!(a.inside(&PixelBox { left: 0, top: 0, right: 10, bottom: 10 }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelBox {
    /// Left edge.
    pub left: i32,
    /// Top edge.
    pub top: i32,
    /// Right edge (exclusive).
    pub right: i32,
    /// Bottom edge (exclusive).
    pub bottom: i32,
}

impl PixelBox {
    /// Whether the two share any pixel.
    pub fn overlaps(&self, other: &PixelBox) -> bool {
        self.left < other.right
            && other.left < self.right
            && self.top < other.bottom
            && other.top < self.bottom
    }

    /// Whether it lies wholly within `area`.
    pub fn inside(&self, area: &PixelBox) -> bool {
        self.left >= area.left
            && self.top >= area.top
            && self.right <= area.right
            && self.bottom <= area.bottom
    }

    fn overlap_area(&self, other: &PixelBox) -> i64 {
        let w = (self.right.min(other.right) - self.left.max(other.left)).max(0);
        let h = (self.bottom.min(other.bottom) - self.top.max(other.top)).max(0);
        i64::from(w) * i64::from(h)
    }
}

/// A label placed: where its text's top-left corner goes, its box, and whether a leader
/// line joins it to its point (when it had to move away from it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placed {
    /// Top-left corner of the text.
    pub at: (i32, i32),
    /// The text's box.
    pub bounds: PixelBox,
    /// Drawn with a line to its point.
    pub leader: bool,
}

/// Places one label per point (`points` in pixels, `sizes` the texts' (width, height)):
/// greedily, in order, at the first candidate position around its point — near ones
/// first, then farther ones with a leader line — whose box stays inside `area` and
/// overlaps no label placed so far, no point's marker (`radius`) and no `obstacle` (a
/// legend). Where none is free, the candidate inside `area` with the least overlap is
/// taken.
///
/// # Example
/// ```
/// use nullspace_plot::{PixelBox, place_labels};
/// let area = PixelBox { left: 0, top: 0, right: 200, bottom: 200 };
/// // two points close together: their labels must not collide
/// let placed = place_labels(&[(100, 100), (104, 102)], &[(60, 14), (60, 14)], 5, &area, &[]);
/// assert!(!placed[0].bounds.overlaps(&placed[1].bounds));
/// // a point at the right edge keeps its label inside
/// let edge = place_labels(&[(198, 100)], &[(60, 14)], 5, &area, &[]);
/// assert!(edge[0].bounds.inside(&area));
/// ```
pub fn place_labels(
    points: &[(i32, i32)],
    sizes: &[(u32, u32)],
    radius: i32,
    area: &PixelBox,
    obstacles: &[PixelBox],
) -> Vec<Placed> {
    let markers: Vec<PixelBox> = points
        .iter()
        .map(|&(x, y)| PixelBox {
            left: x - radius,
            top: y - radius,
            right: x + radius + 1,
            bottom: y + radius + 1,
        })
        .collect();
    let mut placed: Vec<Placed> = Vec::new();
    for (k, (&(x, y), &(w, h))) in points.iter().zip(sizes).enumerate() {
        let (w, h) = (w as i32, h as i32);
        let gap = radius + 3;
        let mut candidates = Vec::new();
        for (reach, leader) in [(0, false), (18, true), (40, true), (70, true)] {
            let d = gap + reach;
            candidates.extend(
                [
                    (x + d, y - d / 2 - h),
                    (x + d, y + d / 2),
                    (x - d - w, y - d / 2 - h),
                    (x - d - w, y + d / 2),
                    (x - w / 2, y - d - h),
                    (x - w / 2, y + d),
                    (x + d, y - h / 2),
                    (x - d - w, y - h / 2),
                ]
                .map(|at| (at, leader)),
            );
        }
        let boxed = |(left, top): (i32, i32)| PixelBox {
            left,
            top,
            right: left + w,
            bottom: top + h,
        };
        let cost = |b: &PixelBox| -> i64 {
            let labels: i64 = placed.iter().map(|p| p.bounds.overlap_area(b)).sum::<i64>()
                + obstacles.iter().map(|o| o.overlap_area(b)).sum::<i64>();
            let points: i64 = markers
                .iter()
                .enumerate()
                .map(|(j, m)| if j == k { 0 } else { m.overlap_area(b) })
                .sum();
            labels + points
        };
        let inside: Vec<((i32, i32), bool)> = candidates
            .iter()
            .copied()
            .filter(|&(at, _)| boxed(at).inside(area))
            .collect();
        let choice = inside
            .iter()
            .find(|&&(at, _)| cost(&boxed(at)) == 0)
            .or_else(|| inside.iter().min_by_key(|&&(at, _)| cost(&boxed(at))))
            .copied()
            .unwrap_or_else(|| {
                // nothing fits: clamp the first candidate into the area
                let (ax, ay) = candidates[0].0;
                let cx = ax.clamp(area.left, (area.right - w).max(area.left));
                let cy = ay.clamp(area.top, (area.bottom - h).max(area.top));
                ((cx, cy), true)
            });
        placed.push(Placed {
            at: choice.0,
            bounds: boxed(choice.0),
            leader: choice.1,
        });
    }
    placed
}

/// Which corner of `area` holds the fewest of `points` under a box of `size`: where a
/// legend covers the least data.
///
/// # Example
/// ```
/// use nullspace_plot::{PixelBox, emptiest_corner};
/// let area = PixelBox { left: 0, top: 0, right: 100, bottom: 100 };
/// // data crowd the top: the legend goes lower left (corners: 0 upper left, 1 upper
/// // right, 2 lower left, 3 lower right; the first of equals)
/// let pts: Vec<(i32, i32)> = (0..30).flat_map(|k| [(k, k), (99 - k, k)]).collect();
/// assert_eq!(emptiest_corner(&pts, (40, 30), &area), 2);
/// ```
pub fn emptiest_corner(points: &[(i32, i32)], size: (u32, u32), area: &PixelBox) -> usize {
    let (w, h) = (size.0 as i32, size.1 as i32);
    let corners = [
        (area.left, area.top),
        (area.right - w, area.top),
        (area.left, area.bottom - h),
        (area.right - w, area.bottom - h),
    ];
    (0..4)
        .min_by_key(|&c| {
            let (l, t) = corners[c];
            points
                .iter()
                .filter(|&&(x, y)| x >= l && x < l + w && y >= t && y < t + h)
                .count()
        })
        .unwrap_or(0)
}

/// Draws `markers` at `points` (pixels) with their labels placed by [`place_labels`]
/// (leader lines where a label moved away, a black ring round each marker if `ring`);
/// returns the placements.
pub(crate) fn draw_markers<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    markers: &[Marker],
    points: &[(i32, i32)],
    area: &PixelBox,
    obstacles: &[PixelBox],
    font_px: u32,
    ring: bool,
) -> Result<Vec<Placed>, PlotError>
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", font_px).into_text_style(root);
    let sizes: Vec<(u32, u32)> = markers
        .iter()
        .map(|m| root.estimate_text_size(&m.label, &font).unwrap_or((0, 0)))
        .collect();
    let radius = if ring { 6 } else { 5 };
    let labels = place_labels(points, &sizes, radius, area, obstacles);
    for ((m, p), l) in markers.iter().zip(points).zip(&labels) {
        if l.leader {
            let b = l.bounds;
            let to = (
                p.0.clamp(b.left, b.right - 1),
                p.1.clamp(b.top, b.bottom - 1),
            );
            root.draw(&PathElement::new(
                vec![*p, to],
                m.color.mix(0.8).stroke_width(1),
            ))
            .map_err(draw_err)?;
        }
        root.draw(&Circle::new(*p, radius, m.color.filled()))
            .map_err(draw_err)?;
        if ring {
            root.draw(&Circle::new(*p, radius, BLACK.stroke_width(1)))
                .map_err(draw_err)?;
        }
        root.draw(&Text::new(m.label.clone(), l.at, font.clone()))
            .map_err(draw_err)?;
    }
    Ok(labels)
}
