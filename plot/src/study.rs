//! The figures of a [`Study`]: Figs. 2–4 of the paper and the task-space paths.

use std::path::{Path, PathBuf};

use super::RGBColor;

use super::{
    ArmDrawing, ArmPanel, ArmsFigure, CurveSet, Figure, JOINT_COLORS, Marker, Motion, MotionRun,
    PlotError, SurfaceFigure, TaskPath, TaskSpaceFigure, TextLayout, TorusFigure, TrajectoryPanel,
    class_color, write_trajectories,
};
use nullspace_analysis::{
    CriticalPoint, Curve, MethodKind, Outcome, Study, StudyPath, TorusMap, Tracking, wrap,
};
use nullspace_runtime::{Extremum, PlanarArm, ToDhArm};

/// The figures, animations and text layouts of a [`Study`], written with plotters (a
/// trait, because the study is the analysis crate's type and its figures are this crate's).
///
/// # Example
/// ```no_run
/// use nullspace_analysis::{Study, StudyOptions};
/// use nullspace_plot::StudyFigures;
/// use nullspace_runtime::DhArm;
/// let arm = DhArm::paper();
/// let study = Study::run(&arm, &StudyOptions::paper(7.5)).unwrap();
/// study.write_figures(&arm, std::path::Path::new("out/paper")).unwrap();
/// ```
pub trait StudyFigures<const N: usize> {
    /// Writes Figs. 2–4, the task-space paths, the arm at each critical point (`arms`) and,
    /// for r = 2, the manifold coloured by H (`manifold`), PNG and SVG each, to `dir`;
    /// returns the files. Figs. 2–3 exist where the study has a map (n = 3: the whole
    /// θ2–θ3 torus; n > 3: a slice). The arm's geometry comes from [`ToDhArm`].
    ///
    /// # Errors
    /// [`PlotError`] if `dir` cannot be created or written.
    ///
    /// # Example
    /// ```no_run
    /// use nullspace_runtime::DhArm;
    /// use nullspace_plot::StudyFigures;
    /// use nullspace_analysis::{Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// let study = Study::run(&arm, &StudyOptions::paper(7.5)).unwrap();
    /// let files = study.write_figures(&arm, std::path::Path::new("out/paper")).unwrap();
    /// assert_eq!(files.len(), 10);
    /// ```
    fn write_figures<const M: usize, const R: usize, A>(
        &self,
        arm: &A,
        dir: &Path,
    ) -> Result<Vec<PathBuf>, PlotError>
    where
        A: PlanarArm<N, M, R> + ToDhArm<N, M, R>;
    /// The runs animated: one GIF per method (`motion_extended_jacobian.gif`,
    /// `motion_gradient_projection.gif`), a panel per run with the arm following the path,
    /// the tip's trace, one clock, and each early stop marked with its outcome; a still of
    /// each at t = 0.5 (`motion_…_still.png`); and one GIF per run, `motion/METHOD_START.gif`.
    ///
    /// # Errors
    /// [`PlotError`] if the arm's geometry is not available (a non-finite parameter) or
    /// a file cannot be written.
    ///
    /// # Example
    /// ```no_run
    /// use nullspace_runtime::DhArm;
    /// use nullspace_plot::StudyFigures;
    /// use nullspace_analysis::{Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// let study = Study::run(&arm, &StudyOptions::paper(7.5)).unwrap();
    /// let files = study.write_animations(&arm, std::path::Path::new("out/paper"), 48).unwrap();
    /// assert_eq!(files.len(), 2 * (2 + 12)); // per method: the grid, its still, 12 runs
    /// ```
    fn write_animations<const M: usize, const R: usize, A>(
        &self,
        arm: &A,
        dir: &Path,
        frames: usize,
    ) -> Result<Vec<PathBuf>, PlotError>
    where
        A: PlanarArm<N, M, R> + ToDhArm<N, M, R>;
    /// Where Figs. 2–3 and the r = 2 manifold figure put their text (see
    /// [`TorusFigure::text_layout`]), by file stem. What the label tests check.
    ///
    /// # Errors
    /// [`PlotError`] if no font is found.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_plot::StudyFigures;
    /// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 32, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let layouts = study.text_layouts().unwrap();
    /// assert_eq!(layouts.iter().map(|(s, _)| s.as_str()).collect::<Vec<_>>(), ["fig2_mcl", "fig3_sfs"]);
    /// assert_eq!(layouts[1].1.labels.len(), 12 + 10); // the critical and the algorithmic points
    /// ```
    fn text_layouts(&self) -> Result<Vec<(String, TextLayout)>, PlotError>;
}

impl<const N: usize> StudyFigures<N> for Study<N> {
    fn write_figures<const M: usize, const R: usize, A>(
        &self,
        arm: &A,
        dir: &Path,
    ) -> Result<Vec<PathBuf>, PlotError>
    where
        A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
    {
        let points = &self.points;
        let mut files = Vec::new();
        if let Some(map) = &self.map {
            torus_figures(self, map, &mut |fig, stem| {
                files.extend(fig.write(dir, stem)?);
                Ok(())
            })?;
        }
        surface_figure(self, &mut |fig, stem| {
            files.extend(fig.write(dir, stem)?);
            Ok(())
        })?;
        let runs: Vec<(usize, MethodKind, &Tracking<N>)> = self
            .runs
            .iter()
            .map(|r| (r.start, r.method.kind(), &r.tracking))
            .collect();
        // Fig. 4: joint trajectories of the extended Jacobian runs.
        let ej: Vec<&(usize, MethodKind, &Tracking<N>)> = runs
            .iter()
            .filter(|r| r.1 == MethodKind::ExtendedJacobian)
            .collect();
        let panels: Vec<TrajectoryPanel> = ej
            .iter()
            .map(|(i, _, r)| TrajectoryPanel {
                title: format!(
                    "start #{i} ({}): {} at t = {:.3}",
                    points[*i].kind, r.outcome, r.t_end
                ),
                samples: r
                    .samples
                    .iter()
                    .map(|s| (s.t, s.theta.iter().copied().collect()))
                    .collect(),
                singular_stop: r.outcome != Outcome::Completed,
            })
            .collect();
        files.extend(write_trajectories(&panels, 3, dir, "fig4_trajectories")?);

        // Task space.
        let desired = desired_path(self);
        let paths: Vec<TaskPath> = ej
            .iter()
            .map(|(i, _, r)| {
                let path = r
                    .samples
                    .iter()
                    .map(|s| arm.position(&s.theta))
                    .map(|x| (x[0], x[1]))
                    .collect();
                (format!("start #{i}"), path, r.outcome != Outcome::Completed)
            })
            .collect();
        // the arm at each start, in its class colour, and where its run stopped early
        let design = arm.to_dh_arm().ok();
        let drawing = |q: &nalgebra::SVector<f64, N>, color, faded| {
            design.as_ref().map(|d| ArmDrawing {
                frames: d.frames(q),
                kinds: self.joint_kinds.to_vec(),
                color,
                faded,
            })
        };
        let panels: Vec<ArmPanel> = ej
            .iter()
            .filter_map(|(i, _, r)| {
                let c = &points[*i];
                let color = class_color(c.kind);
                let start = drawing(&c.theta, color, false)?;
                let stop = (r.outcome != Outcome::Completed)
                    .then(|| drawing(&r.theta_end, color, true))
                    .flatten();
                Some(ArmPanel {
                    title: format!("#{i} {}, H = {:.3}", point_name(c), c.h),
                    note: format!("{} at t = {:.3}", r.outcome, r.t_end),
                    arms: std::iter::once(start).chain(stop).collect(),
                    tip: r
                        .samples
                        .iter()
                        .map(|s| arm.position(&s.theta))
                        .map(|x| (x[0], x[1]))
                        .collect(),
                })
            })
            .collect();
        if !panels.is_empty() {
            let fig = ArmsFigure {
                title: "The arm at each critical point and the run of the extended Jacobian method from it (faded: where it stopped)".into(),
                desired: &desired,
                panels: &panels,
                columns: panels.len().min(6),
            };
            files.extend(fig.write(dir, "arms")?);
        }
        // the task-space figure keeps to the two-stage starts, so the paths stay readable
        let arms: Vec<ArmDrawing> = ej
            .iter()
            .enumerate()
            .filter(|(_, (i, _, _))| points[*i].global_max)
            .filter_map(|(k, (i, _, _))| {
                drawing(
                    &points[*i].theta,
                    JOINT_COLORS[k % JOINT_COLORS.len()],
                    false,
                )
            })
            .collect();
        let figure = TaskSpaceFigure {
            desired: &desired,
            runs: &paths,
            arms: &arms,
        };
        files.extend(figure.write(dir, "task_space")?);
        Ok(files)
    }

    fn write_animations<const M: usize, const R: usize, A>(
        &self,
        arm: &A,
        dir: &Path,
        frames: usize,
    ) -> Result<Vec<PathBuf>, PlotError>
    where
        A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
    {
        let design = arm
            .to_dh_arm()
            .map_err(|e| PlotError::Draw(format!("the arm's geometry: {e}")))?;
        let desired = desired_path(self);
        let mut files = Vec::new();
        for method in [MethodKind::ExtendedJacobian, MethodKind::GradientProjection] {
            let all = self.runs.iter().filter(|r| r.method.kind() == method);
            let total = all.clone().count();
            let runs: Vec<MotionRun> = all
                .take(MAX_ANIMATED)
                .map(|r| {
                    let c = &self.points[r.start];
                    let s = &r.tracking.samples;
                    // at most ~4 samples a frame are worth keeping
                    let stride = (s.len() / (4 * frames.max(1))).max(1);
                    let mut samples: Vec<(f64, Vec<[f64; 2]>)> = s
                        .iter()
                        .step_by(stride)
                        .map(|x| (x.t, design.frames(&x.theta)))
                        .collect();
                    if let Some(last) = s.last()
                        && samples.last().is_none_or(|p| p.0 < last.t)
                    {
                        samples.push((last.t, design.frames(&last.theta)));
                    }
                    MotionRun {
                        title: format!("#{} {}", r.start, c.kind),
                        samples,
                        kinds: self.joint_kinds.to_vec(),
                        color: class_color(c.kind),
                        stop: (r.tracking.outcome != Outcome::Completed)
                            .then(|| r.tracking.outcome.to_string()),
                    }
                })
                .collect();
            if runs.is_empty() {
                continue;
            }
            let motion = Motion {
                title: if total > MAX_ANIMATED {
                    format!(
                        "{method} from the {MAX_ANIMATED} critical points of largest H (of {total})"
                    )
                } else {
                    format!("{method} from each critical point")
                },
                desired: &desired,
                runs: &runs,
                columns: runs.len().min(6),
                frames,
                duration: 1.0,
            };
            let path = dir.join(format!("motion_{}.gif", method.name()));
            motion.write_gif(&path)?;
            files.push(path);
            // a still halfway, for pages and prints that do not animate
            let still = dir.join(format!("motion_{}_still.png", method.name()));
            motion.write_still(&still, 0.5)?;
            files.push(still);
            // and each run on its own, to share or embed alone
            for (run, start) in runs
                .iter()
                .zip(self.runs.iter().filter(|r| r.method.kind() == method))
            {
                let single = Motion {
                    title: format!("{method}, start #{}", start.start),
                    runs: std::slice::from_ref(run),
                    columns: 1,
                    ..motion
                };
                let path =
                    dir.join("motion")
                        .join(format!("{}_{}.gif", method.name(), start.start));
                single.write_gif(&path)?;
                files.push(path);
            }
        }
        Ok(files)
    }

    fn text_layouts(&self) -> Result<Vec<(String, TextLayout)>, PlotError> {
        let mut out = Vec::new();
        if let Some(map) = &self.map {
            torus_figures(self, map, &mut |fig, stem| {
                out.push((stem.to_string(), fig.text_layout()?));
                Ok(())
            })?;
        }
        surface_figure(self, &mut |fig, stem| {
            out.push((stem.to_string(), fig.text_layout()?));
            Ok(())
        })?;
        Ok(out)
    }
}

/// The desired path in the plane, 201 points along it.
fn desired_path<const N: usize>(study: &Study<N>) -> Vec<(f64, f64)> {
    (0..=200)
        .map(|k| study.options.path.point(f64::from(k) / 200.0))
        .map(|x| (x[0], x[1]))
        .collect()
}

/// The r = 2 manifold coloured by H, handed to `emit` with its file stem (no mesh, no
/// figure).
fn surface_figure<const N: usize>(
    study: &Study<N>,
    emit: &mut dyn FnMut(&SurfaceFigure<'_>, &str) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let Some(mesh) = &study.mesh else {
        return Ok(());
    };
    let points = &study.points;
    // (θ2, θ3) of each vertex, H there; the critical points by class
    let verts: Vec<(f64, f64, f64)> = mesh
        .mesh
        .vertices
        .iter()
        .zip(&mesh.h)
        .map(|(v, &h)| (v[0], v[1], h))
        .collect();
    let markers = points
        .iter()
        .enumerate()
        .map(|(i, c)| Marker {
            at: (wrap(c.theta[1]), wrap(c.theta[2])),
            label: format!("#{i}"),
            color: class_color(c.kind),
        })
        .collect();
    let [x, y] = study.options.target;
    let phi = if study.dims.1 == 3 {
        format!(", {}", study.options.phi)
    } else {
        String::new()
    };
    let legend = [Extremum::Maximum, Extremum::Saddle, Extremum::Minimum]
        .into_iter()
        .filter(|&k| points.iter().any(|c| c.kind == k))
        .map(|k| (k.to_string(), class_color(k)))
        .collect();
    let fig = SurfaceFigure {
        title: format!("Self-motion manifold of ({x}, {y}{phi}): H, largest over θ4"),
        axes: ("θ2 [rad]".into(), "θ3 [rad]".into()),
        points: &verts,
        triangles: &mesh.mesh.triangles,
        markers,
        legend,
    };
    emit(&fig, "manifold")
}

/// Figs. 2–3, each handed to `emit` with its file stem.
fn torus_figures<const N: usize>(
    study: &Study<N>,
    map: &TorusMap<N>,
    emit: &mut dyn FnMut(&TorusFigure<'_>, &str) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let points = &study.points;
    let alg: Vec<(f64, f64)> = study
        .algorithmic
        .iter()
        .map(|p| (p.theta[0], p.theta[1]))
        .collect();
    let (blue, red, green, black): (RGBColor, RGBColor, RGBColor, RGBColor) = (
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(0, 0, 0),
    );
    let (ja, jb) = map.slice.axes;
    let axes = (format!("θ{} [rad]", ja + 1), format!("θ{} [rad]", jb + 1));
    // n > 3: a slice through the global maximum, on which |x| = ρ traces the
    // manifolds and only the slice's base is a critical point for sure
    let sliced = N > 3;
    let position = study.dims.1 == 2;
    let base = study.two_stage_start().unwrap_or_default();
    let mcl = map.mcl();
    let radii: Vec<(f64, Vec<Curve>)> = if position {
        manifold_radii(study.options.reach)
            .into_iter()
            .map(|r| (r, map.manifold(r)))
            .collect()
    } else {
        Vec::new()
    };
    let radii_label = format!(
        "{} |x| = {}",
        if sliced {
            "traces of self-motion manifolds"
        } else {
            "self-motion manifolds"
        },
        radii
            .iter()
            .map(|(r, _)| format!("{r}"))
            .collect::<Vec<_>>()
            .join(", ")
    );

    // Fig. 2: the MCL (dotted) with self-motion manifolds (solid).
    let mut curves = vec![CurveSet {
        curves: &mcl,
        color: red,
        dotted: true,
        label: if study.dims.2 == 1 {
            "MCL: g = Zᵀ∇H = 0".into()
        } else {
            String::new()
        },
    }];
    for (k, (_, c)) in radii.iter().enumerate() {
        curves.push(CurveSet {
            curves: c,
            color: blue,
            dotted: false,
            label: if k == 0 {
                radii_label.clone()
            } else {
                String::new()
            },
        });
    }
    let where_ = if sliced {
        format!(" on the θ{}–θ{} slice through #{base}", ja + 1, jb + 1)
    } else {
        String::new()
    };
    let manifold_word = if sliced {
        "trace of manifold"
    } else {
        "self-motion manifold"
    };
    let fig2 = TorusFigure {
        title: if study.dims.2 == 1 {
            format!("Fig. 2: MCL with self-motion manifolds{where_}")
        } else {
            format!(
                "Fig. 2: self-motion manifolds{where_} (r = {})",
                study.dims.2
            )
        },
        axes: axes.clone(),
        shade: None,
        curves,
        markers: vec![],
    };
    emit(&fig2, "fig2_mcl")?;

    // Fig. 3: the SFS (unshaded), inflection curves, the manifolds of the target and
    // of the path's farthest point (the paper: |x| = 2 and 4), critical points.
    let inflection = map.inflection();
    let start_radius = study.options.target[0].hypot(study.options.target[1]);
    let far_radius = study.options.path.farthest();
    let (start_curves, far_curves) = if position {
        (map.manifold(start_radius), map.manifold(far_radius))
    } else {
        (Vec::new(), Vec::new())
    };
    let markers: Vec<Marker> = points
        .iter()
        .enumerate()
        .filter(|&(i, _)| !sliced || i == base)
        .map(|(i, c)| Marker {
            at: (wrap(c.theta[ja]), wrap(c.theta[jb])),
            label: format!("#{i} {}", point_name(c)),
            color: class_color(c.kind),
        })
        .chain(alg.iter().filter(|_| !sliced).map(|&at| Marker {
            at,
            label: "alg.".into(),
            color: black,
        }))
        .collect();
    let fig3 = TorusFigure {
        title: format!(
            "Fig. 3: {}{where_}, {}",
            if sliced {
                "SFS (unshaded)"
            } else {
                "singularity-free space (unshaded)"
            },
            match study.options.path {
                StudyPath::Circle(c) => format!("r = {}, c = {}", c.r, c.c),
                StudyPath::Line { from, to } =>
                    format!("line ({}, {}) → ({}, {})", from[0], from[1], to[0], to[1]),
            }
        ),
        axes: axes.clone(),
        shade: Some((
            &map.max_eigenvalue,
            map.grid,
            "ZᵀBZ ≥ 0 (outside the SFS)".into(),
        )),
        curves: vec![
            CurveSet {
                curves: &inflection,
                color: black,
                dotted: false,
                label: "inflection: ZᵀBZ = 0".into(),
            },
            CurveSet {
                curves: &mcl,
                color: red,
                dotted: true,
                label: if mcl.is_empty() {
                    String::new()
                } else {
                    "MCL".into()
                },
            },
            CurveSet {
                curves: &start_curves,
                color: blue,
                dotted: true,
                label: format!("{manifold_word} |x| = {start_radius} (start)"),
            },
            CurveSet {
                curves: &far_curves,
                color: green,
                dotted: true,
                label: format!(
                    "{manifold_word} |x| = {far_radius} (farthest on the {})",
                    if study.options.path.is_closed() {
                        "circle"
                    } else {
                        "line"
                    }
                ),
            },
        ],
        markers,
    };
    emit(&fig3, "fig3_sfs")?;
    Ok(())
}

/// What a figure calls a critical point: "global max" or its class.
fn point_name<const N: usize>(c: &CriticalPoint<N>) -> String {
    if c.global_max {
        "global max".to_string()
    } else {
        c.kind.to_string()
    }
}

/// The most runs one animation shows (its panels): the starts of largest H.
const MAX_ANIMATED: usize = 24;

/// Radii of the self-motion manifolds Fig. 2 draws: the whole numbers below the
/// reach (1, …, 7 for the paper's 7.5), or seven even steps for an arm shorter than 3.
fn manifold_radii(reach: f64) -> Vec<f64> {
    if reach >= 3.0 {
        (1..).map(f64::from).take_while(|&r| r < reach).collect()
    } else {
        (1..=7).map(|k| reach * f64::from(k) / 8.0).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::manifold_radii;

    #[test]
    fn radii_follow_the_reach() {
        assert_eq!(manifold_radii(7.5), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(manifold_radii(4.0), [1.0, 2.0, 3.0]);
        let short = manifold_radii(2.0);
        assert_eq!(short.len(), 7);
        assert!(short.iter().all(|&r| r > 0.0 && r < 2.0));
    }
}
