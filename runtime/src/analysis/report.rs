//! The tables of a [`Study`], as text: what the example `paper` and `nullspace analyze`
//! print. Formatting lives here, apart from the analysis that produces the numbers.

use core::fmt;

use super::study::wrapped;
use super::{MethodKind, Study};

/// The tables of the paper's Section IV.
impl fmt::Display for Study {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let o = &self.options;
        let [x, y] = o.target;
        writeln!(
            f,
            "Self-motion manifold of x = ({x}, {y}): {} component(s), length {:.4} rad",
            self.manifolds.len(),
            self.manifolds.iter().map(|m| m.length).sum::<f64>()
        )?;
        writeln!(
            f,
            "\nCritical points of H (g = Zᵀ∇H = 0), refined on [f − x ; g] = 0:"
        )?;
        writeln!(
            f,
            "{:>3}  {:>9} {:>9} {:>9}  {:>8} {:>10}  {:<10}",
            "#", "θ1", "θ2", "θ3", "H", "ZᵀBZ", "kind"
        )?;
        for (i, c) in self.points.iter().enumerate() {
            let t = wrapped(&c.theta);
            writeln!(
                f,
                "{i:>3}  {:>9.5} {:>9.5} {:>9.5}  {:>8.4} {:>10.4}  {:<10} {}",
                t[0],
                t[1],
                t[2],
                c.h,
                c.curvature,
                c.kind,
                if c.global_max { "global max" } else { "" }
            )?;
        }
        let (r, c) = (o.circle.r, o.circle.c);
        writeln!(
            f,
            "\nTracking the circle of Eq. 18 (r = {r}, c = {c}) from each start:"
        )?;
        writeln!(
            f,
            "{:>3}  {:<20} {:<24} {:>7} {:>7}  {:>22}",
            "#", "method", "outcome", "t_end", "closed", "invertible |x| range"
        )?;
        let (lo, hi) = ((c - r).abs(), c + r);
        for run in &self.runs {
            let t = &run.tracking;
            let closed = t.closed.map_or("-".to_string(), |b| b.to_string());
            let range = if run.method.kind() == MethodKind::ExtendedJacobian {
                let w = &self.workspaces[run.start];
                let covers = if w.covers(lo, hi) {
                    format!(" ⊇ [{lo}, {hi}]")
                } else {
                    String::new()
                };
                format!("[{:.3}, {:.3}]{covers}", w.inner.0, w.outer.0)
            } else {
                String::new()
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
                "\nTwo-stage choice: start #{i} (H = {:.4}, the global maximum): {} at t = {:.4}, joint path closed: {:?}",
                self.points[i].h, t.outcome, t.t_end, t.closed
            )?;
        }
        writeln!(
            f,
            "\nθ2–θ3 torus ({}×{} grid): SFS fraction {:.4}; {} algorithmic singular points (MCL ∩ ZᵀBZ = 0, Newton-refined):",
            self.map.grid,
            self.map.grid,
            self.map.sfs_fraction(),
            self.algorithmic.len()
        )?;
        for (a, b) in &self.algorithmic {
            writeln!(f, "    (θ2, θ3) = ({a:>8.5}, {b:>8.5})")?;
        }
        Ok(())
    }
}
