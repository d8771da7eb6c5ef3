//! The `nullspace` command: code generation and the paper's analysis for planar arms
//! described in TOML, in the vocabulary of `#[derive(PlanarArm)]`.
//!
//! | file | job |
//! |---|---|
//! | `args.rs` | the command line (clap) |
//! | `description.rs` | TOML → validated spec, errors with line and column |
//! | `codegen.rs` | spec → the derive's Rust |
//! | `eval.rs` | every quantity at one configuration |
//! | `analyze.rs` | the study, its JSON and figures (the arm from `nullspace-interp`) |
//! | `sweep.rs` | designs over link lengths → CSV |
//! | `output.rs` | atomic writes |
//! | `error.rs` | failures and exit codes |
//!
//! # Example
//! ```
//! use clap::Parser;
//! let cli = nullspace_cli::args::Cli::try_parse_from(["nullspace", "codegen", "arm.toml"]).unwrap();
//! assert!(matches!(cli.command, nullspace_cli::args::Command::Codegen { .. }));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analyze;
pub mod args;
pub mod codegen;
pub mod description;
pub mod error;
pub mod eval;
pub mod output;
pub mod sweep;

use std::io::Write as _;
use std::path::Path;

use args::{Cli, Command};
use error::CliError;
use nullspace_analysis::{Circle, StudyPath};

/// This process's command line, arguments with spaces or quotes single-quoted.
fn command_line() -> String {
    let quote = |a: String| {
        if a.is_empty() || a.contains([' ', '"', '\'', '\\']) {
            format!("'{}'", a.replace('\'', "'\\''"))
        } else {
            a
        }
    };
    let mut args = std::env::args();
    let first = args.next().map(|p| {
        Path::new(&p)
            .file_name()
            .map_or(p.clone(), |n| n.to_string_lossy().into_owned())
    });
    first
        .into_iter()
        .chain(args)
        .map(quote)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Reads and validates a description file.
///
/// # Errors
/// [`CliError::Read`] or [`CliError::Description`].
///
/// # Example
/// ```
/// let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"));
/// assert_eq!(nullspace_cli::load(path).unwrap().name, "PaperArm");
/// assert!(nullspace_cli::load(std::path::Path::new("no/such.toml")).is_err());
/// ```
pub fn load(path: &Path) -> Result<description::Description, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(description::parse(&path.display().to_string(), &text)?)
}

/// Writes `text` to standard output; a closed pipe (`| head`) is not an error.
fn report(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::Write {
            path: "<stdout>".into(),
            source: e,
        }),
        _ => Ok(()),
    }
}

/// What a parsed `analyze` command asks for, quoting `command_line` in its report;
/// `None` for another command.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from([
///     "nullspace", "analyze", "arm.toml", "--line", "1,0,2,0", "--out", "out",
/// ]).unwrap();
/// let r = nullspace_cli::analyze_request(&cli.command, "nullspace analyze".into()).unwrap();
/// assert_eq!(r.target, vec![1.0, 0.0]); // where the path starts
/// assert_eq!((r.grid, r.animations), (256, Some(48)));
/// ```
pub fn analyze_request(command: &Command, command_line: String) -> Option<analyze::Request> {
    let Command::Analyze {
        target,
        circle,
        line,
        grid,
        slice,
        no_animations,
        frames,
        starts,
        basis,
        certify,
        ..
    } = command
    else {
        return None;
    };
    let path = match *line {
        Some([x0, y0, x1, y1]) => StudyPath::Line {
            from: [x0, y0],
            to: [x1, y1],
        },
        None => StudyPath::Circle(Circle {
            r: circle.0,
            c: circle.1,
        }),
    };
    // The stage-1 target is where the path starts unless given.
    // (+ 0.0 turns the −0 of −r sin 0 into 0 for the report)
    let target = target.as_ref().map_or_else(
        || path.point(0.0).iter().map(|v| v + 0.0).collect(),
        |t| t.0.clone(),
    );
    Some(analyze::Request {
        target,
        path,
        grid: *grid as usize,
        slice: slice.map(|[a, b]| [a - 1, b - 1]),
        command: command_line,
        animations: (!no_animations).then_some(usize::from(*frames)),
        starts: starts.map(|s| match s {
            args::StartsArg::All => nullspace_analysis::Starts::All,
            args::StartsArg::Maxima => nullspace_analysis::Starts::Maxima,
        }),
        basis: match basis {
            args::BasisArg::Pivoted => nullspace_runtime::NullBasis::Pivoted,
            args::BasisArg::Adjugate => nullspace_runtime::NullBasis::Adjugate,
        },
        certify: certify.map(|seconds| nullspace_analysis::CertifyOptions {
            seconds,
            ..Default::default()
        }),
    })
}

/// Runs one command, printing its report to standard output.
///
/// # Errors
/// The command's [`CliError`]; nothing partial is left on disk.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from(["nullspace", "codegen", "no/such.toml"]).unwrap();
/// let e = nullspace_cli::run(cli).unwrap_err();
/// assert_eq!(e.exit_code(), 66);
/// ```
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Codegen { arm, output } => {
            let d = load(&arm)?;
            let code = codegen::generate(&d, &arm.display().to_string())?;
            match output {
                Some(path) => output::write_atomic(&path, code.as_bytes())?,
                None => report(&code)?,
            }
        }
        Command::Eval { arm, q, qd, json } => {
            let d = load(&arm)?;
            let qd = qd.as_ref().map(|v| v.0.as_slice());
            report(&eval::eval(&d, &arm.display().to_string(), &q.0, qd, json)?)?;
        }
        Command::Analyze {
            ref arm,
            ref out,
            quiet,
            ..
        } => {
            let d = load(arm)?;
            let file = arm.display().to_string();
            let request = analyze_request(&cli.command, command_line())
                .ok_or(CliError::Usage("not an analyze command".into()))?;
            let done = analyze::analyze(&d, &file, &request, out, quiet)?;
            report(&format!(
                "{}\nWrote {}/study.json, report.html and the figures ({}; PNG and SVG){}.\n",
                done.report,
                out.display(),
                done.figures.join(", "),
                if done.animations > 0 {
                    format!("; {} animations (motion_*.gif, motion/)", done.animations)
                } else {
                    String::new()
                }
            ))?;
        }
        Command::Sweep {
            arm,
            links,
            circle,
            phi,
            grid,
            out,
            quiet,
        } => {
            let d = load(&arm)?;
            let file = arm.display().to_string();
            if !phi.is_finite() {
                return Err(CliError::Usage(format!("--phi {phi} is not finite")));
            }
            let rows = sweep::sweep(&d, &file, &links, circle, phi, grid as usize, quiet)?;
            output::write_atomic(&out, sweep::csv(&rows).as_bytes())?;
            let completed = rows
                .iter()
                .filter(|r| r.outcome == Some(nullspace_analysis::Outcome::Completed))
                .count();
            report(&format!(
                "{} designs: the two-stage method completed the circle for {completed}; CSV written to {}\n",
                rows.len(),
                out.display()
            ))?;
        }
    }
    Ok(())
}
