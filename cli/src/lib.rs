//! The `nullspace` command: the command line of [`nullspace_commands`]. Each subcommand's
//! arguments convert into that command's typed request, and everything else (the
//! description, the work, its outputs) is the library's; here are the parsing, the
//! progress bars, the messages and the exit codes.
//!
//! | file | job |
//! |---|---|
//! | `args.rs` | the command line (clap) |
//! | `progress.rs` | progress bars on standard error |
//! | `lib.rs` | arguments → requests, running them, exit codes |
//!
//! # Example
//! ```
//! use clap::Parser;
//! let cli = nullspace_cli::args::Cli::try_parse_from(["nullspace", "codegen", "arm.toml"]).unwrap();
//! assert!(matches!(cli.command, nullspace_cli::args::Command::Codegen { .. }));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod args;
pub mod progress;

use std::io::Write as _;
use std::path::Path;

use args::{Cli, Command};
use nullspace_analysis::{Circle, StudyPath};
use nullspace_commands::{Error, analyze, codegen, eval, optimize, output, sweep};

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

/// The arm at `path`; for a URDF file, says on standard error which chain it read and
/// the plane's coordinates (the task's x and y are in them).
fn load(
    path: &Path,
    urdf: &args::UrdfArgs,
) -> Result<nullspace_interp::description::Description, Error> {
    let (d, plane) = nullspace_commands::load_arm(path, &urdf.options())?;
    if let Some(plane) = plane {
        eprintln!("{}: {plane}", path.display());
    }
    Ok(d)
}

/// Writes `text` to standard output; a closed pipe (`| head`) is not an error.
fn report(text: &str) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Error::Write {
            path: "<stdout>".into(),
            source: e,
        }),
        _ => Ok(()),
    }
}

/// The exit codes, sysexits.h's names.
pub mod exit {
    /// EX_USAGE: an argument is wrong (clap's own usage errors exit with 2).
    pub const USAGE: u8 = 64;
    /// EX_DATAERR: the description is not valid, or the command cannot take it.
    pub const DATA: u8 = 65;
    /// EX_NOINPUT: the description cannot be read.
    pub const NO_INPUT: u8 = 66;
    /// EX_SOFTWARE: an internal error (a bug).
    pub const SOFTWARE: u8 = 70;
    /// EX_CANTCREAT: an output cannot be written.
    pub const CANT_CREATE: u8 = 73;
    /// The analysis ran and stopped without a result.
    pub const ANALYSIS: u8 = 1;
    /// EX_UNAVAILABLE: the machine has not the memory the request needs.
    pub const UNAVAILABLE: u8 = 69;
}

/// The process exit code of `e`: 65 bad input data, 66 unreadable input, 64 usage, 73
/// cannot create output, 69 not enough memory for the request, 70 internal error, 1
/// analysis failure.
///
/// # Example
/// ```
/// let e = nullspace_interp::description::parse("a.toml", "[[joint]").unwrap_err();
/// use nullspace_cli::{exit, exit_code};
/// assert_eq!(exit_code(&e.into()), exit::DATA);
/// ```
pub fn exit_code(e: &Error) -> u8 {
    match e {
        Error::Read { .. } => exit::NO_INPUT,
        Error::Description(_) | Error::Unsupported { .. } => exit::DATA,
        Error::Invalid { .. } => exit::USAGE,
        Error::TooLarge { .. } => exit::UNAVAILABLE,
        Error::Write { .. } | Error::Plot(_) => exit::CANT_CREATE,
        Error::Codegen(_) | Error::Internal { .. } => exit::SOFTWARE,
        Error::Analysis(_) => exit::ANALYSIS,
    }
}

/// `e` as the command line says it: a request's field by the flag that set it.
///
/// # Example
/// ```
/// use nullspace_commands::Error;
/// let e = Error::Invalid { field: "links", message: "link 4: the arm has links 1 to 3".into() };
/// assert_eq!(nullspace_cli::message(&e), "--link: link 4: the arm has links 1 to 3");
/// ```
pub fn message(e: &Error) -> String {
    let (Error::Invalid { field, .. } | Error::TooLarge { field, .. }) = e else {
        return e.to_string();
    };
    let flag = match *field {
        "links" => "link".to_string(),
        "animations" => "frames".to_string(),
        other => other.replace('_', "-"),
    };
    // both say `field: …`: the flag that set the field takes its place
    let text = e.to_string();
    let rest = text.strip_prefix(&format!("{field}: ")).unwrap_or(&text);
    format!("--{flag}: {rest}")
}

/// The request of a parsed `analyze` command, quoting `provenance` in its report; `None`
/// for another command.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from([
///     "nullspace", "analyze", "arm.toml", "--line", "1,0,2,0", "--out", "out",
/// ]).unwrap();
/// let r = nullspace_cli::analyze_request(&cli.command, "nullspace analyze".into()).unwrap();
/// assert_eq!(r.target(), vec![1.0, 0.0]); // where the path starts
/// assert_eq!((r.grid, r.animations), (256, Some(48))); // the request's defaults
/// ```
pub fn analyze_request(command: &Command, provenance: String) -> Option<analyze::Request> {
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
        time_limit,
        ..
    } = command
    else {
        return None;
    };
    let path = study_path(*circle, *line);
    Some(analyze::Request {
        target: target.as_ref().map(|t| t.0.clone()),
        path,
        grid: *grid,
        slice: *slice,
        animations: (!no_animations).then_some(*frames),
        starts: match starts {
            None => nullspace_analysis::Starts::ByRedundancy,
            Some(args::StartsArg::All) => nullspace_analysis::Starts::All,
            Some(args::StartsArg::Maxima) => nullspace_analysis::Starts::Maxima,
        },
        basis: match basis {
            args::BasisArg::Pivoted => nullspace_runtime::NullBasis::Pivoted,
            args::BasisArg::Adjugate => nullspace_runtime::NullBasis::Adjugate,
        },
        certify: certify.map(|seconds| {
            let defaults = nullspace_analysis::CertifyOptions::default();
            nullspace_analysis::CertifyOptions {
                seconds: seconds.unwrap_or(defaults.seconds),
                ..defaults
            }
        }),
        provenance,
        time_limit: *time_limit,
    })
}

/// The request of a parsed `optimize` command for the arm `d` (whose names `--vary` reads).
///
/// # Errors
/// [`Error::Invalid`] for a variable or objective the arm or the language does not have.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from([
///     "nullspace", "optimize", "arm.toml", "--vary", "a2=1:3", "--out", "out",
/// ]).unwrap();
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// let r = nullspace_cli::optimize_request(&cli.command, &d).unwrap();
/// assert_eq!((r.vary[0].name.as_str(), r.restarts), ("a2", 4)); // the request's defaults
/// ```
pub fn optimize_request(
    command: &Command,
    d: &nullspace_interp::description::Description,
) -> Result<optimize::Request, Error> {
    let Command::Optimize {
        vary,
        objective,
        circle,
        line,
        phi,
        max_total_length,
        within_reach,
        restarts,
        iterations,
        seed,
        grid,
        method,
        ..
    } = command
    else {
        return Err(Error::Internal {
            step: "reading the optimize command",
            detail: "not an optimize command".into(),
        });
    };
    let defaults = optimize::Request::default();
    Ok(optimize::Request {
        vary: vary
            .iter()
            .map(|v| optimize::Variable::parse(d, v))
            .collect::<Result<_, _>>()?,
        objective: optimize::Objective::parse(objective)?,
        task: optimize::Task {
            path: study_path(*circle, *line),
            phi: *phi,
            grid: *grid,
            ..defaults.task
        },
        max_total_length: *max_total_length,
        within_reach: *within_reach,
        restarts: *restarts,
        iterations: *iterations,
        seed: *seed,
        method: match method {
            args::MethodArg::NelderMead => optimize::Method::NelderMead,
            args::MethodArg::Gradient => optimize::Method::Gradient,
        },
    })
}

/// The path of `--circle` or `--line`.
fn study_path(circle: (f64, f64), line: Option<[f64; 4]>) -> StudyPath {
    match line {
        Some([x0, y0, x1, y1]) => StudyPath::Line {
            from: [x0, y0],
            to: [x1, y1],
        },
        None => StudyPath::Circle(Circle {
            r: circle.0,
            c: circle.1,
        }),
    }
}

/// Runs one command, printing its report to standard output.
///
/// # Errors
/// The command's [`Error`]; nothing partial is left on disk.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from(["nullspace", "codegen", "no/such.toml"]).unwrap();
/// let e = nullspace_cli::run(cli).unwrap_err();
/// assert_eq!(nullspace_cli::exit_code(&e), 66);
/// ```
pub fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Codegen { arm, urdf, output } => {
            let d = load(&arm, &urdf)?;
            let request = codegen::Request {
                provenance: format!("`nullspace codegen {}{}`", arm.display(), urdf.flags()),
            };
            let code = codegen::generate(&d, &request)?;
            match output {
                Some(path) => output::write_atomic(&path, code.as_bytes())?,
                None => report(&code)?,
            }
        }
        Command::Eval {
            arm,
            urdf,
            q,
            qd,
            json,
        } => {
            let d = load(&arm, &urdf)?;
            let request = eval::Request {
                q: &q.0,
                qd: qd.as_ref().map(|v| v.0.as_slice()),
                quantities: None,
            };
            report(&eval::render(
                &d,
                &arm.display().to_string(),
                &request,
                json,
            )?)?;
        }
        Command::Analyze {
            ref arm,
            ref urdf,
            ref out,
            quiet,
            ..
        } => {
            let d = load(arm, urdf)?;
            let file = arm.display().to_string();
            let request = analyze_request(&cli.command, command_line()).ok_or(Error::Internal {
                step: "reading the analyze command",
                detail: "not an analyze command".into(),
            })?;
            let bar = progress::spinner(quiet);
            let done = analyze::analyze(&d, &file, &request, out, &mut |step| {
                progress::show(&bar, step)
            });
            bar.finish_and_clear();
            let done = done?;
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
            urdf,
            links,
            circle,
            phi,
            grid,
            out,
            quiet,
        } => {
            let d = load(&arm, &urdf)?;
            let file = arm.display().to_string();
            let total = links.iter().fold(1usize, |t, l| t.saturating_mul(l.count));
            let request = sweep::Request {
                links,
                circle: Circle {
                    r: circle.0,
                    c: circle.1,
                },
                phi,
                grid,
            };
            let bar = progress::designs(total, quiet);
            let rows = sweep::sweep(&d, &file, &request, &|| bar.inc(1));
            bar.finish_and_clear();
            let rows = rows?;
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

        Command::Optimize {
            ref arm,
            ref urdf,
            ref out,
            quiet,
            figure_grid,
            no_study,
            ..
        } => {
            let d = load(arm, urdf)?;
            let file = arm.display().to_string();
            let request = optimize_request(&cli.command, &d)?;
            // an unwritable --out fails now, not after the search (and an --out made here
            // is removed again if the search fails)
            let made = !out.exists();
            std::fs::create_dir_all(out).map_err(|source| Error::Write {
                path: out.clone(),
                source,
            })?;
            let bar = progress::spinner(quiet);
            bar.set_message(format!(
                "optimizing: {} runs of at most {} iterations",
                request.restarts, request.iterations
            ));
            let best = optimize::optimize(&d, &file, &request);
            bar.finish_and_clear();
            let best = best.inspect_err(|_| {
                if made {
                    let _ = std::fs::remove_dir(out);
                }
            })?;
            let study = analyze::Request {
                path: request.task.path,
                grid: 128,
                animations: None,
                provenance: command_line(),
                ..analyze::Request::default()
            };
            let bar = progress::spinner(quiet);
            bar.set_message("writing the figure and the optimum's study");
            let written = optimize::write(
                &d,
                &file,
                &request,
                &best,
                out,
                figure_grid,
                (!no_study).then_some(&study),
            );
            bar.finish_and_clear();
            let written = written?;
            let x: Vec<String> = request
                .vary
                .iter()
                .zip(&best.x)
                .map(|(v, x)| format!("{} = {x:.6}", v.name))
                .collect();
            let terms: Vec<String> = optimize::Term::ALL
                .iter()
                .zip(best.terms)
                .filter_map(|((_, name), v)| v.map(|v| format!("{name} {v:.6}")))
                .collect();
            // a flat objective has no optimum to speak of: say so
            let flat = best.trace.iter().all(|r| r.objective == best.objective);
            report(&format!(
                "Optimum after {} designs ({} run{}): {} (objective {:.6}; {}){}\nWrote {}/{}{}.\n",
                best.trace.len(),
                request.restarts,
                if request.restarts == 1 { "" } else { "s" },
                x.join(", "),
                best.objective,
                terms.join(", "),
                if flat {
                    "\nEvery design evaluated scored the same: the objective does not depend on these variables here."
                } else {
                    ""
                },
                out.display(),
                written.files.join(", "),
                if written.study.is_some() {
                    ", study/"
                } else {
                    ""
                }
            ))?;
        }
    }
    Ok(())
}
