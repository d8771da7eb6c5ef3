//! `report.html`: one self-contained page of a study — the command that produced it, the
//! tables of critical points, components, runs, the two-stage choice and the singular
//! sets, every figure inline (PNG as data URIs) and the options as they ran. No script,
//! no external resource: it opens offline in any browser.

use std::fmt::Write as _;
use std::path::Path;

use nullspace_analysis::{MethodKind, StudySummary, closed_in_words};

use crate::PlotError;

/// Standard base64 (RFC 4648, padded), for the data URIs.
///
/// # Example
/// ```
/// use nullspace_plot::report::base64;
/// assert_eq!(base64(b"Man"), "TWFu");
/// assert_eq!(base64(b"Ma"), "TWE=");
/// assert_eq!(base64(b""), "");
/// ```
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Text made safe for HTML.
///
/// # Example
/// ```
/// assert_eq!(nullspace_plot::report::escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
/// ```
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The algorithmic points a table lists; the rest are in `study.json`.
const ALGORITHMIC_ROWS: usize = 60;

const STYLE: &str = "body{font-family:sans-serif;max-width:1600px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.2em .5em;text-align:right}\
th{background:#f0f0f0}td.l{text-align:left}pre{background:#f6f6f6;padding:.8em;overflow-x:auto}\
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{color:#555}\
.maximum{color:#2ca02c}.saddle{color:#ff7f0e}.minimum{color:#d62728}.bad{color:#d62728;font-weight:bold}";

fn row(cells: &[String]) -> String {
    let mut s = String::from("<tr>");
    for c in cells {
        let _ = write!(s, "<td>{c}</td>");
    }
    s + "</tr>"
}

fn head(cells: &[&str]) -> String {
    let mut s = String::from("<tr>");
    for c in cells {
        let _ = write!(s, "<th>{}</th>", escape(c));
    }
    s + "</tr>"
}

/// `dir/file` as an inline image with its caption.
fn embed(dir: &Path, file: &str, mime: &str, id: &str, caption: &str) -> Result<String, PlotError> {
    let path = dir.join(file);
    let bytes = std::fs::read(&path).map_err(|source| PlotError::Read {
        path: path.display().to_string(),
        source,
    })?;
    let (id, alt) = (escape(id), escape(file.trim_end_matches(".png")));
    Ok(format!(
        "<figure id=\"{id}\"><img alt=\"{alt}\" src=\"data:image/{mime};base64,{}\"><figcaption>{}</figcaption></figure>",
        base64(&bytes),
        escape(caption)
    ))
}

/// The page for a study whose figures are in `dir` (`figures`: their stems, each with a
/// PNG; `animations`: GIF file names), produced by `command`.
///
/// # Errors
/// [`PlotError::Read`] if a figure cannot be read.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let page = nullspace_plot::report::html(&study.summary(None), &study.to_string(), std::path::Path::new("."), &[], &[], "nullspace analyze paper.toml").unwrap();
/// assert!(page.starts_with("<!DOCTYPE html>") && page.contains("id=\"critical-points\""));
/// assert_eq!(page.matches("<td><span class=\"maximum\">").count(), 6);
/// ```
pub fn html(
    summary: &StudySummary,
    tables: &str,
    dir: &Path,
    figures: &[String],
    animations: &[String],
    command: &str,
) -> Result<String, PlotError> {
    let mut s = String::new();
    let a = &summary.arm;
    let _ = write!(
        s,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>nullspace report</title><style>{STYLE}</style></head><body>"
    );
    let _ = write!(
        s,
        "<h1>nullspace: Section IV on an arm with n = {}, m = {}, r = {}</h1><p>Produced by</p><pre id=\"command\">{}</pre>",
        a.n,
        a.m,
        a.r,
        escape(command)
    );
    if let Some(d) = &summary.meta.design {
        let joints: Vec<String> = d
            .joints
            .iter()
            .map(|j| format!("{} a = {}, θ = {}", j.kind, j.a, j.theta))
            .collect();
        let _ = write!(
            s,
            "<p>{} task; joints base to tip: {}.</p>",
            d.task,
            escape(&joints.join("; "))
        );
    }
    if let Some(p) = &summary.partial {
        let _ = write!(
            s,
            "<p id=\"partial\" class=\"warning\"><strong>Partial:</strong> the time limit of {} s was reached; not done: {}.</p>",
            p.time_limit,
            escape(&p.not_done.join("; "))
        );
    }

    // critical points
    let _ = write!(
        s,
        "<h2>Critical points of H on the self-motion manifold</h2><table id=\"critical-points\">"
    );
    let mut cols: Vec<String> = vec!["#".into()];
    cols.extend((1..=a.n).map(|k| format!("θ{k}")));
    cols.extend(
        [
            "H",
            "principal curvatures",
            "kind",
            "index",
            "component",
            "",
        ]
        .iter()
        .map(|c| (*c).to_string()),
    );
    s += &head(&cols.iter().map(String::as_str).collect::<Vec<_>>());
    for (i, p) in summary.critical_points.iter().enumerate() {
        let mut cells = vec![i.to_string()];
        cells.extend(p.theta.iter().map(|v| format!("{v:.5}")));
        let k: Vec<String> = p
            .curvature_eigenvalues
            .iter()
            .map(|v| format!("{v:.4}"))
            .collect();
        cells.extend([
            format!("{:.4}", p.h),
            k.join(", "),
            format!("<span class=\"{0}\">{0}</span>", p.kind),
            p.index.to_string(),
            p.component.map_or("-".into(), |c| c.to_string()),
            if p.global_max {
                "global max".into()
            } else {
                String::new()
            },
        ]);
        s += &row(&cells);
    }
    s += "</table>";

    // components and the Morse check
    let _ = write!(
        s,
        "<h2>Components and the Morse check</h2><p>On a closed component, Σ(−1)<sup>index</sup> over the critical points equals the Euler characteristic χ (for r = 2, V − E + F of the component's mesh), and where the Betti numbers b<sub>k</sub> are known (every joint revolute: a planar polygon space) there are at least b<sub>k</sub> critical points of index k.</p><table id=\"components\">"
    );
    s += &head(&[
        "component",
        "dimension",
        "critical points",
        "Σ(−1)^index",
        "χ",
        "V, E, F",
        "Betti numbers",
        "by index",
        "check",
    ]);
    let tuple = |v: &[usize]| {
        let parts: Vec<String> = v.iter().map(ToString::to_string).collect();
        format!("({})", parts.join(", "))
    };
    for (k, c) in summary.components.iter().enumerate() {
        let check = match c.consistent() {
            // a count that passes is consistent, not proven: no ✓ for it
            Some(true) => c.check.to_string(),
            Some(false) => format!(
                "<span class=\"bad\">✗ {}</span>",
                escape(&c.check.to_string())
            ),
            None => escape(&c.check.to_string()),
        };
        s += &row(&[
            k.to_string(),
            c.dimension.to_string(),
            c.critical_points.len().to_string(),
            c.morse_sum.to_string(),
            c.euler_characteristic.map_or("-".into(), |x| x.to_string()),
            c.mesh.map_or("-".into(), |m| {
                format!("{}, {}, {}", m.vertices, m.edges, m.faces)
            }),
            c.betti.as_deref().map_or("-".into(), tuple),
            tuple(&c.index_counts),
            check,
        ]);
    }
    s += "</table>";

    // runs
    let _ = write!(
        s,
        "<h2>Tracking from each critical point</h2><table id=\"tracking\">"
    );
    s += &head(&["start", "method", "outcome", "t_end", "joint path closed"]);
    for r in &summary.tracking {
        s += &row(&[
            r.start.to_string(),
            r.method.to_string(),
            r.outcome.to_string(),
            format!("{:.4}", r.t_end),
            closed_in_words(r.closed).to_string(),
        ]);
    }
    s += "</table>";
    let best = summary.critical_points.iter().position(|p| p.global_max);
    let run = best.and_then(|i| {
        summary
            .tracking
            .iter()
            .find(|r| r.start == i && r.method == MethodKind::ExtendedJacobian)
    });
    if let (Some(i), Some(r)) = (best, run) {
        let _ = write!(
            s,
            "<h2>The two-stage method</h2><p id=\"two-stage\">Start #{i}, the global maximum of H = {:.4} on the initial manifold: the extended Jacobian method ends <b>{}</b> at t = {:.4}; joint path closed: {}.</p>",
            summary.critical_points[i].h,
            r.outcome,
            r.t_end,
            closed_in_words(r.closed)
        );
    }

    // singularities
    let _ = write!(s, "<h2>Singularities</h2>");
    if let Some(p) = summary.sfs_fraction {
        let hw = summary.sfs_half_width.map_or(String::new(), |h| {
            format!(" ± {h:.4} (95 %, quasi-Monte Carlo over the θ1-quotient)")
        });
        let _ = write!(s, "<p>SFS fraction {p:.4}{hw}.</p>");
    }
    let alg = &summary.algorithmic_singular_points;
    // a pose task's points are samples of its curves, in the curves' order
    let (what, order) = if summary.algorithmic_curves.is_empty() {
        ("algorithmic singular points", "by radius")
    } else {
        (
            "samples of the algorithmic singular curves",
            "in the curves' order",
        )
    };
    let _ = write!(
        s,
        "<p>{} {what} (g = 0, det ZᵀBZ = 0){}.</p><table id=\"algorithmic\">",
        alg.len(),
        if alg.len() > ALGORITHMIC_ROWS {
            format!("; the first {ALGORITHMIC_ROWS} {order}, all in study.json")
        } else {
            String::new()
        }
    );
    s += &head(&["|x|", "heading φ − arg x", "θ2, …, θn (θ1 = 0)"]);
    for p in alg.iter().take(ALGORITHMIC_ROWS) {
        let t: Vec<String> = p.theta.iter().map(|v| format!("{v:.5}")).collect();
        s += &row(&[
            format!("{:.5}", p.radius),
            p.heading.map_or("-".into(), |h| format!("{h:.4}")),
            t.join(", "),
        ]);
    }
    s += "</table>";
    let curves = &summary.algorithmic_curves;
    if !curves.is_empty() {
        let _ = write!(
            s,
            "<p>The samples, 0.05 rad of arc apart, are of {} algorithmic singular curves, each traced whole:</p><table id=\"algorithmic-curves\">",
            curves.len()
        );
        s += &head(&[
            "closed",
            "length",
            "|x|",
            "wrist radius",
            "kinematic singularities on it",
            "samples (algorithmic_singular_points in study.json)",
        ]);
        for c in curves {
            s += &row(&[
                if c.closed {
                    "closed".into()
                } else {
                    let ends: Vec<&str> = c.ends.iter().map(|e| e.words()).collect();
                    format!("open: {}", ends.join("; "))
                },
                format!("{:.5}", c.length),
                format!("{:.5} – {:.5}", c.radius[0], c.radius[1]),
                c.wrist_radius
                    .map_or("-".into(), |w| format!("{:.5} – {:.5}", w[0], w[1])),
                c.singular_crossings.to_string(),
                format!("{}, from index {}", c.samples, c.first_sample),
            ]);
        }
        s += "</table>";
    }

    // figures
    let _ = write!(s, "<h2>Figures</h2>");
    for stem in figures {
        let file = format!("{stem}.png");
        s += &embed(
            dir,
            &file,
            "png",
            &format!("fig-{stem}"),
            &format!("{file} (SVG beside it)"),
        )?;
    }
    if !animations.is_empty() {
        let _ = write!(s, "<h2>The runs animated</h2>");
        for name in animations {
            s += &embed(dir, name, "gif", &format!("anim-{name}"), name)?;
        }
    }

    // what ran
    let options = serde_json::to_string_pretty(&summary.meta.options).unwrap_or_default();
    let _ = write!(
        s,
        "<h2>Options</h2><pre id=\"options\">{}</pre><details><summary>The tables as printed</summary><pre>{}</pre></details><p>nullspace {}</p></body></html>",
        escape(&options),
        escape(tables),
        summary.meta.crate_version
    );
    Ok(s)
}
