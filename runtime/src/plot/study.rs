//! The figures of a [`Study`]: Figs. 2–4 of the paper and the task-space paths.

use std::path::{Path, PathBuf};

use super::RGBColor;

use super::{
    CurveSet, Marker, PlotError, TaskPath, TorusFigure, TrajectoryPanel, write_task_paths,
    write_trajectories,
};
use crate::analysis::{Curve, Outcome, Study, Task, Tracking, extremum_name, outcome_name, wrap};
use crate::{Extremum, PlanarArm};

impl Study {
    /// Writes Figs. 2–4 and the task-space paths (PNG and SVG each) to `dir`; returns the files.
    ///
    /// # Errors
    /// [`PlotError`] if `dir` cannot be created or written.
    ///
    /// # Example
    /// ```no_run
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// let study = Study::run(&arm, &StudyOptions::paper(7.5)).unwrap();
    /// let files = study.write_figures(&arm, std::path::Path::new("out/paper")).unwrap();
    /// assert_eq!(files.len(), 8);
    /// ```
    pub fn write_figures<A: PlanarArm<3, 2, 1>>(
        &self,
        arm: &A,
        dir: &Path,
    ) -> Result<Vec<PathBuf>, PlotError> {
        let (map, points, alg, task) = (
            &self.map,
            &self.points,
            &self.algorithmic,
            &self.options.circle,
        );
        let runs: Vec<(usize, &str, &Tracking<3>)> = self
            .runs
            .iter()
            .map(|r| (r.start, r.method, &r.tracking))
            .collect();
        let (blue, red, green, black): (RGBColor, RGBColor, RGBColor, RGBColor) = (
            RGBColor(31, 119, 180),
            RGBColor(214, 39, 40),
            RGBColor(44, 160, 44),
            RGBColor(0, 0, 0),
        );
        let axes = ("θ2 [rad]".to_string(), "θ3 [rad]".to_string());
        let mcl = map.mcl();
        let radii: Vec<(f64, Vec<Curve>)> = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
            .iter()
            .map(|&r| (r, map.manifold(r)))
            .collect();
        let mut files = Vec::new();

        // Fig. 2: the MCL (dotted) with self-motion manifolds (solid).
        let mut curves = vec![CurveSet {
            curves: &mcl,
            color: red,
            dotted: true,
            label: "MCL: g = Zᵀ∇H = 0".into(),
        }];
        for (r, c) in &radii {
            curves.push(CurveSet {
                curves: c,
                color: blue,
                dotted: false,
                label: if *r == 1.0 {
                    "self-motion manifolds |x| = 1, 2, …, 7".into()
                } else {
                    String::new()
                },
            });
        }
        let fig2 = TorusFigure {
            title: "Fig. 2: MCL with self-motion manifolds".into(),
            axes: axes.clone(),
            shade: None,
            curves,
            markers: vec![],
        };
        files.extend(fig2.write(dir, "fig2_mcl")?);

        // Fig. 3: the SFS (unshaded), inflection curves, manifolds |x| = 2 and 4, critical points.
        let inflection = map.inflection();
        let markers: Vec<Marker> = points
            .iter()
            .enumerate()
            .map(|(i, c)| Marker {
                at: (wrap(c.theta[1]), wrap(c.theta[2])),
                label: format!(
                    "#{i} {}",
                    if c.global_max {
                        "global max"
                    } else {
                        extremum_name(c.kind)
                    }
                ),
                color: if c.kind == Extremum::Maximum {
                    green
                } else {
                    red
                },
            })
            .chain(alg.iter().map(|&at| Marker {
                at,
                label: "alg.".into(),
                color: black,
            }))
            .collect();
        let fig3 = TorusFigure {
            title: "Fig. 3: singularity-free space (unshaded), r = 1, c = 3".into(),
            axes: axes.clone(),
            shade: Some((
                &map.curvature,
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
                    label: "MCL".into(),
                },
                CurveSet {
                    curves: &radii[1].1,
                    color: blue,
                    dotted: true,
                    label: "self-motion manifold |x| = 2".into(),
                },
                CurveSet {
                    curves: &radii[3].1,
                    color: green,
                    dotted: true,
                    label: "self-motion manifold |x| = 4".into(),
                },
            ],
            markers,
        };
        files.extend(fig3.write(dir, "fig3_sfs")?);

        // Fig. 4: joint trajectories of the extended Jacobian runs.
        let ej: Vec<&(usize, &str, &Tracking<3>)> =
            runs.iter().filter(|r| r.1 == "extended_jacobian").collect();
        let panels: Vec<TrajectoryPanel> = ej
            .iter()
            .map(|(i, _, r)| TrajectoryPanel {
                title: format!(
                    "start #{i} ({}): {} at t = {:.3}",
                    extremum_name(points[*i].kind),
                    outcome_name(r.outcome),
                    r.t_end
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
        let desired: Vec<(f64, f64)> = (0..=200)
            .map(|k| task.position(k as f64 / 200.0))
            .map(|x| (x[0], x[1]))
            .collect();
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
        files.extend(write_task_paths(&desired, &paths, dir, "task_space")?);
        Ok(files)
    }
}
