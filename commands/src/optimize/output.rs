//! What `optimize` writes: the optimum as a description, the trace, the objective's
//! figure over the first two variables with the trace on it, and the optimum's study.

use std::path::Path;

use nullspace_interp::description::{Description, to_toml};
use nullspace_plot::{Figure, ObjectiveFigure};

use super::{Optimum, PENALTY, Request, objective_at, trace_csv};
use crate::analyze::{self, Analysis};
use crate::error::Error;
use crate::output::write_atomic;

/// What [`write()`] wrote.
#[derive(Debug)]
pub struct Written {
    /// The files, relative to the output directory.
    pub files: Vec<String>,
    /// The optimum's study, if one was asked for.
    pub study: Option<Analysis>,
}

/// Writes `out/optimum.toml`, `out/trace.csv`, with `figure_grid` ≥ 2 the objective over
/// the first two variables (`objective.png`/`.svg`, the others at the optimum) from a
/// `figure_grid`² sweep of it, and with `study` the optimum's analysis in `out/study/`.
///
/// # Errors
/// [`Error::Write`] or [`Error::Plot`] for an unwritable `out`; as [`analyze::analyze`].
pub fn write(
    d: &Description,
    file: &str,
    request: &Request,
    optimum: &Optimum,
    out: &Path,
    figure_grid: usize,
    study: Option<&analyze::Request>,
) -> Result<Written, Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let names: Vec<&str> = request.vary.iter().map(|v| v.name.as_str()).collect();
    let header = format!(
        "# Found by `nullspace optimize` from {file}: {} = {} at {}\n",
        objective_text(request),
        optimum.objective,
        names
            .iter()
            .zip(&optimum.x)
            .map(|(n, x)| format!("{n} = {x}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    write_atomic(
        &out.join("optimum.toml"),
        (header + &to_toml(&optimum.design)).as_bytes(),
    )?;
    write_atomic(
        &out.join("trace.csv"),
        trace_csv(&names, &optimum.trace).as_bytes(),
    )?;
    let mut files = vec!["optimum.toml".to_string(), "trace.csv".to_string()];
    if figure_grid >= 2 {
        figure(d, file, request, optimum, out, figure_grid)?;
        files.extend(["objective.png".into(), "objective.svg".into()]);
    }
    let study = match study {
        Some(r) => Some(analyze::analyze(
            &optimum.design,
            file,
            r,
            &out.join("study"),
            &mut |_| {},
        )?),
        None => None,
    };
    Ok(Written { files, study })
}

/// The objective as a user would write it.
fn objective_text(request: &Request) -> String {
    request
        .objective
        .terms
        .iter()
        .map(|(w, t)| {
            if *w == 1.0 {
                t.name().to_string()
            } else {
                format!("{w} * {}", t.name())
            }
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// The objective on a grid of the first two variables (one: a curve), in parallel.
fn figure(
    d: &Description,
    file: &str,
    request: &Request,
    optimum: &Optimum,
    out: &Path,
    g: usize,
) -> Result<(), Error> {
    let two = request.vary.len() >= 2;
    let count = if two { g * g } else { g };
    let at = |k: usize| {
        let mut x = optimum.x.clone();
        let step = |v: &super::Variable, i: usize| v.at(i as f64 / (g - 1) as f64);
        x[0] = step(&request.vary[0], k % g);
        if two {
            x[1] = step(&request.vary[1], k / g);
        }
        objective_at(d, file, request, &x).map_or(f64::NAN, |(v, _)| v)
    };
    let values = nullspace_runtime::parallel::map(count, at);
    let point = |x: &[f64], objective: f64| (x[0], if two { x[1] } else { objective });
    let trace: Vec<(f64, f64)> = optimum
        .trace
        .iter()
        .map(|r| point(&r.x, r.objective))
        .collect();
    let v = |i: usize| (request.vary[i].lo, request.vary[i].hi);
    ObjectiveFigure {
        names: (
            request.vary[0].name.clone(),
            two.then(|| request.vary[1].name.clone()),
        ),
        x: v(0),
        y: if two { v(1) } else { (0.0, 1.0) },
        grid: g,
        values: &values,
        floor: PENALTY,
        trace: &trace,
        best: point(&optimum.x, optimum.objective),
        title: objective_text(request),
    }
    .write(out, "objective")?;
    Ok(())
}
