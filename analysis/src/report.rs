//! The tables of a [`Study`], as text: what the example `paper` and `nullspace analyze`
//! print. Formatting lives here, apart from the analysis that produces the numbers.

use core::fmt;

use super::torus::wrapped;
use super::{MethodKind, Study, StudyPath};

/// The tables of the paper's Section IV, for any arm: a θ column per joint, the
/// invertible workspace where there is one, the map where there is one, and a warning
/// for every component whose Morse count does not match its Euler characteristic.
impl<const N: usize> fmt::Display for Study<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let o = &self.options;
        let (_, m, r) = self.dims;
        let [x, y] = o.target;
        let target = if m == 3 {
            format!("({x}, {y}, {})", o.phi)
        } else {
            format!("({x}, {y})")
        };
        if r == 1 {
            writeln!(
                f,
                "Self-motion manifold of x = {target}: {} component(s), length {:.4} rad",
                self.manifolds.len(),
                self.manifolds.iter().map(|m| m.length).sum::<f64>()
            )?;
        } else if let Some(mesh) = &self.mesh {
            writeln!(
                f,
                "Self-motion manifold of x = {target}: a surface, meshed in (θ2, θ3, θ4) on a {g}³ grid: {} component(s){}",
                mesh.components.len(),
                if mesh.resolved {
                    ""
                } else {
                    " (the mesh changes under refinement: χ not trusted)"
                },
                g = o.mesh_grid,
            )?;
        } else {
            writeln!(
                f,
                "Self-motion manifold of x = {target}: dimension {r}, sampled by {} projected configurations",
                o.samples
            )?;
        }
        writeln!(
            f,
            "\nCritical points of H (g = Zᵀ∇H = 0), refined on [f − x ; g] = 0:"
        )?;
        let thetas: String = (1..=N)
            .map(|k| format!(" {:>9}", format!("θ{k}")))
            .collect();
        let curvature = if r == 1 { "ZᵀBZ" } else { "max κ" };
        writeln!(
            f,
            "{:>3} {thetas}  {:>8} {:>10}  {:<10}",
            "#", "H", curvature, "kind"
        )?;
        for (i, c) in self.points.iter().enumerate() {
            let t: String = wrapped(&c.theta, &self.joint_kinds)
                .iter()
                .map(|v| format!(" {v:>9.5}"))
                .collect();
            writeln!(
                f,
                "{i:>3} {t}  {:>8.4} {:>10.4}  {:<10} {}",
                c.h,
                c.curvature,
                c.kind,
                if c.global_max { "global max" } else { "" }
            )?;
        }
        for (k, c) in self.components().iter().enumerate() {
            if let Some(mesh) = c.mesh {
                writeln!(
                    f,
                    "component {k}: mesh V − E + F = {} − {} + {} = {}{}; Σ(−1)^index over its {} critical points = {}",
                    mesh.vertices,
                    mesh.edges,
                    mesh.faces,
                    mesh.euler_characteristic(),
                    if mesh.closed {
                        ""
                    } else {
                        " (open: it reaches the box)"
                    },
                    c.critical_points.len(),
                    c.morse_sum
                )?;
            }
            let tuple = |v: &[usize]| {
                let parts: Vec<String> = v.iter().map(ToString::to_string).collect();
                format!("({})", parts.join(", "))
            };
            let betti = c.betti.as_deref().map_or("unknown".into(), tuple);
            writeln!(
                f,
                "{}component {k}: Betti numbers {betti}, critical points by index {}: {}",
                if c.consistent() == Some(false) {
                    "warning: "
                } else {
                    ""
                },
                tuple(&c.index_counts),
                c.check
            )?;
        }
        if let Some(c) = &self.certificate {
            writeln!(f, "{}", super::certify::in_words(c))?;
        }
        let starts = match o.starts {
            super::Starts::All | super::Starts::ByRedundancy => "start",
            super::Starts::Maxima => "maximum (the other critical points are not tracked)",
        };
        let (lo, hi) = match o.path {
            StudyPath::Circle(c) => {
                writeln!(
                    f,
                    "\nTracking the circle of Eq. 18 (r = {}, c = {}) from each {}:",
                    c.r, c.c, starts
                )?;
                ((c.c - c.r).abs(), c.c + c.r)
            }
            StudyPath::Line { from, to } => {
                writeln!(
                    f,
                    "\nTracking the line from ({}, {}) to ({}, {}) from each {starts}:",
                    from[0], from[1], to[0], to[1]
                )?;
                let (a, b) = (from[0].hypot(from[1]), to[0].hypot(to[1]));
                (a.min(b), a.max(b))
            }
        };
        writeln!(
            f,
            "{:>3}  {:<20} {:<24} {:>7} {:>7}  {:>22}",
            "#", "method", "outcome", "t_end", "closed", "invertible |x| range"
        )?;
        for run in &self.runs {
            let t = &run.tracking;
            let closed = closed_in_words(t.closed);
            let range = match self.workspaces.get(run.start).copied().flatten() {
                Some(w) if run.method.kind() == MethodKind::ExtendedJacobian => {
                    let covers = if w.covers(lo, hi) {
                        format!(" ⊇ [{lo}, {hi}]")
                    } else {
                        String::new()
                    };
                    format!("[{:.3}, {:.3}]{covers}", w.inner.0, w.outer.0)
                }
                _ => String::new(),
            };
            writeln!(
                f,
                "{:>3}  {:<20} {:<24} {:>7.4} {:>7}  {range:>22}",
                run.start,
                run.method.kind().to_string(),
                t.outcome.to_string(),
                t.t_end,
                closed
            )?;
        }
        if let Some(i) = self.two_stage_start()
            && let Some(run) = self.run_of(i, MethodKind::ExtendedJacobian)
        {
            let t = &run.tracking;
            writeln!(
                f,
                "\nTwo-stage choice: start #{i} (H = {:.4}, the global maximum): {} at t = {:.4}, joint path closed: {}",
                self.points[i].h,
                t.outcome,
                t.t_end,
                closed_in_words(t.closed)
            )?;
        }
        let slice = self.map.as_ref().filter(|_| N > 3);
        if let Some(map) = slice {
            let (a, b) = map.slice.axes;
            writeln!(
                f,
                "\nθ{}–θ{} slice through start #{} (θ1 = 0, the other joints held there; {}×{} grid): SFS fraction of the slice {:.4}",
                a + 1,
                b + 1,
                self.two_stage_start().unwrap_or_default(),
                map.grid,
                map.grid,
                map.sfs_fraction()
            )?;
        }
        if let Some(map) = self.map.as_ref().filter(|_| N == 3) {
            writeln!(
                f,
                "\nθ2–θ3 torus ({}×{} grid): SFS fraction {:.4}; {} algorithmic singular points (MCL ∩ ZᵀBZ = 0, Newton-refined):",
                map.grid,
                map.grid,
                map.sfs_fraction(),
                self.algorithmic.len()
            )?;
            for p in &self.algorithmic {
                let (a, b) = (p.theta[0], p.theta[1]);
                writeln!(f, "    (θ2, θ3) = ({a:>8.5}, {b:>8.5})")?;
            }
        }
        if let Some(e) = &self.sfs {
            writeln!(
                f,
                "\nθ1-quotient torus T^{} ({} Halton points): SFS fraction {:.4} ± {:.4} (95 %)",
                N - 1,
                e.samples,
                e.fraction,
                e.half_width
            )?;
            if m == 2 {
                let a = self.algorithmic_search;
                writeln!(
                    f,
                    "{} algorithmic singular points (g = 0, det ZᵀBZ = 0, Newton-refined; {} rounds, {} seeds, {}; {} found by tracking), by |x|:",
                    self.algorithmic.len(),
                    a.rounds,
                    a.seeds,
                    if a.converged {
                        "the last two adding none"
                    } else {
                        "stopped at the seed limit with new points still coming: there may be more"
                    },
                    a.found_by_tracking
                )?;
                for p in &self.algorithmic {
                    let t: Vec<String> = p.theta.iter().map(|v| format!("{v:>8.5}")).collect();
                    writeln!(
                        f,
                        "    |x| = {:.5} at (θ2, …) = ({})",
                        p.radius,
                        t.join(", ")
                    )?;
                }
            } else {
                let a = self.algorithmic_search;
                let c = &self.algorithmic_curves;
                let closed = c.iter().filter(|c| c.closed).count();
                writeln!(
                    f,
                    "{} algorithmic singular curves (g = 0, det ZᵀBZ = 0, traced whole; {} closed, {} open; {} rounds, {} seeds, {}; {} found by tracking), by least |x|:",
                    c.len(),
                    closed,
                    c.len() - closed,
                    a.rounds,
                    a.seeds,
                    if a.converged {
                        "the last two adding none"
                    } else {
                        "stopped at the seed limit with new curves still coming: there may be more"
                    },
                    a.found_by_tracking
                )?;
                for c in c {
                    let wrist = c.wrist_radius.map_or(String::new(), |w| {
                        format!(", wrist radius {:.5}–{:.5}", w[0], w[1])
                    });
                    let ends = if c.closed {
                        "closed".to_string()
                    } else {
                        let words: Vec<String> =
                            c.ends.iter().map(|e| e.words().to_string()).collect();
                        format!("open, ending at {}", words.join(" and at "))
                    };
                    let through = match c.singular_crossings {
                        0 => String::new(),
                        k => format!(", through a kinematic singularity {k}×"),
                    };
                    writeln!(
                        f,
                        "    {ends}, length {:.5}, |x| {:.5}–{:.5}{wrist}{through}",
                        c.length, c.radius[0], c.radius[1]
                    )?;
                }
            }
        }
        if let Some(p) = &self.partial {
            writeln!(
                f,
                "\nPartial: the time limit of {} s was reached; not done: {}.",
                p.time_limit,
                p.not_done.join("; ")
            )?;
        }
        Ok(())
    }
}

/// Whether a run's joint path closed, in words: "yes", "no", or "-" for a run that did
/// not complete. What the text report and the HTML report print.
///
/// # Example
/// ```
/// use nullspace_analysis::closed_in_words;
/// assert_eq!([Some(true), Some(false), None].map(closed_in_words), ["yes", "no", "-"]);
/// ```
pub fn closed_in_words(closed: Option<bool>) -> &'static str {
    match closed {
        Some(true) => "yes",
        Some(false) => "no",
        None => "-",
    }
}
