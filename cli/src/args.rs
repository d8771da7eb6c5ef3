//! The command line.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use nullspace_commands::sweep::{self, LinkRange};
use nullspace_commands::{analyze, optimize};

const EXAMPLES: &str = "\
Examples:
  nullspace codegen examples/paper.toml -o src/paper_arm.rs
  nullspace analyze examples/paper.toml --target 2,0 --circle 1,3 --out out/cli
  nullspace sweep examples/paper.toml --link 1=2.5:3.5:5 --link 3=1.5:2.5:5 --out sweep.csv

Exit status: 0 success, 1 analysis failed, 2 or 64 usage, 65 invalid description,
66 unreadable input, 73 output not writable, 70 internal error.";

const ABOUT: &str =
    "Closed-form solvers and the redundancy analysis of planar arms described in TOML.";

/// The command line: closed-form solvers and the redundancy analysis of planar arms described in TOML.
///
/// # Example
/// ```
/// use clap::Parser;
/// let cli = nullspace_cli::args::Cli::try_parse_from(["nullspace", "analyze", "arm.toml", "--out", "out"]).unwrap();
/// let nullspace_cli::args::Command::Analyze { grid, target, line, .. } = cli.command else { panic!() };
/// assert_eq!((grid, target, line), (256, None, None));
/// ```
#[derive(Debug, Parser)]
// `about` is given so that clap does not print this doc comment (and its example) as help.
#[command(name = "nullspace", version, about = ABOUT, long_about = None, after_help = EXAMPLES)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Which chain of a URDF file is the arm (every command takes these with a `.urdf` arm).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct UrdfArgs {
    /// For a .urdf arm: the link the chain starts at (default: the root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// For a .urdf arm: the link the chain ends at (default: the one leaf below the base).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// For a .urdf arm: `position` (default) or `pose` (x, y and the tip link's angle).
    #[arg(long, value_name = "TASK")]
    pub task: Option<String>,
}

impl UrdfArgs {
    /// The flags as given, each with a leading space (for a provenance line).
    ///
    /// # Example
    /// ```
    /// let u = nullspace_cli::args::UrdfArgs { tip: Some("flange".into()), ..Default::default() };
    /// assert_eq!(u.flags(), " --tip flange");
    /// ```
    pub fn flags(&self) -> String {
        [
            ("base", &self.base),
            ("tip", &self.tip),
            ("task", &self.task),
        ]
        .into_iter()
        .filter_map(|(flag, v)| v.as_ref().map(|v| format!(" --{flag} {v}")))
        .collect()
    }

    /// As the library takes them.
    pub fn options(&self) -> nullspace_interp::urdf::UrdfOptions {
        nullspace_interp::urdf::UrdfOptions {
            base: self.base.clone(),
            tip: self.tip.clone(),
            task: self.task.clone(),
        }
    }
}

/// The subcommands.
///
/// # Example
/// ```
/// use clap::Parser;
/// use nullspace_cli::args::{Cli, Command};
/// let cli = Cli::try_parse_from(["nullspace", "sweep", "arm.toml", "--link", "2=1:3:5", "--out", "s.csv"]).unwrap();
/// let Command::Sweep { links, .. } = cli.command else { panic!() };
/// assert_eq!((links[0].link, links[0].count), (2, 5));
/// ```
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Write the Rust that #[derive(PlanarArm)] generates for the arm.
    #[command(after_help = "Example:\n  nullspace codegen examples/paper.toml -o src/paper_arm.rs")]
    Codegen {
        /// The arm: a TOML description, or a planar chain in a URDF file (.urdf).
        arm: PathBuf,
        /// Which chain of a .urdf arm.
        #[command(flatten)]
        urdf: UrdfArgs,
        /// Output file (written atomically); standard output if absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Print every quantity at one configuration: the quantity table (f, J, ∇²F_i, D, w, ∇w,
    /// ∇²w, H, ∇H, ∇²H, Z, g, y, …), then σ(J), λ, an orthonormal Z with its g and ZᵀBZ, the
    /// principal curvatures, and with --qd J̇ and J̇θ̇.
    #[command(
        after_help = "Example:\n  nullspace eval examples/paper.toml --q 0,1,-0.5\n  nullspace eval examples/four_r.toml --q 0.1,0.5,0.5,0.5 --qd 1,0,0,-1 --json"
    )]
    Eval {
        /// The arm (TOML, or a planar chain in a .urdf file): any arm `analyze` takes.
        arm: PathBuf,
        /// Which chain of a .urdf arm.
        #[command(flatten)]
        urdf: UrdfArgs,
        /// The configuration θ, one value per joint (radians; a prismatic joint's extension).
        #[arg(long, value_name = "Q1,Q2,...", value_parser = configuration, allow_hyphen_values = true)]
        q: Configuration,
        /// Joint velocities θ̇: adds J̇ and J̇θ̇ (the bias acceleration).
        #[arg(long, value_name = "QD1,QD2,...", value_parser = configuration, allow_hyphen_values = true)]
        qd: Option<Configuration>,
        /// JSON instead of a table (undefined quantities are null, named under "undefined").
        #[arg(long)]
        json: bool,
    },
    /// Run the paper's analysis: critical points, tracking, maps, figures and JSON.
    #[command(
        after_help = "Example:\n  nullspace analyze examples/paper.toml --target 2,0 --circle 1,3 --out out/cli\n\nWrites DIR/study.json and the figures (PNG and SVG); prints the tables."
    )]
    Analyze {
        /// The arm (TOML, or a planar chain in a .urdf file): any arm the derive takes (n ≤ 7 here).
        arm: PathBuf,
        /// Which chain of a .urdf arm.
        #[command(flatten)]
        urdf: UrdfArgs,
        /// The target x0 whose self-motion manifold holds the starts (default: the path's
        /// start); a pose task takes X,Y,PHI (PHI in radians, held along the path; default 0).
        #[arg(long, value_name = "X,Y[,PHI]", value_parser = target, allow_hyphen_values = true)]
        target: Option<Target>,
        /// The task: a circle of radius R centred at (C, 0) (Eq. 18).
        #[arg(long, value_name = "R,C", default_value = "1,3", value_parser = circle, conflicts_with = "line", allow_hyphen_values = true)]
        circle: (f64, f64),
        /// The task: a straight line from (X0, Y0) to (X1, Y1) instead of the circle.
        #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = line, allow_hyphen_values = true)]
        line: Option<[f64; 4]>,
        /// Side of the θ2–θ3 map grid.
        #[arg(long, default_value_t = analyze::Request::default().grid)]
        grid: usize,
        /// For n > 3, the two revolute joints J,K (numbered from 1, base excluded) of the
        /// map's slice through the global maximum (default: the first two after the base).
        #[arg(long, value_name = "J,K", value_parser = slice)]
        slice: Option<[usize; 2]>,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Which critical points to track the path from: all of them, or the maxima only
        /// (the two-stage method's candidates). Default: all for r ≤ 2, maxima for r ≥ 3,
        /// whose manifolds have hundreds of saddles.
        #[arg(long, value_enum)]
        starts: Option<StartsArg>,
        /// The null basis of the extended Jacobian method's g and y: `pivoted` (of full
        /// rank wherever J is), or `adjugate`, the paper's fixed pivot J_m, whose extra
        /// stops where det J_m = 0 (r > 1) are reported as representational singularities.
        #[arg(long, value_enum, default_value_t = BasisArg::of(analyze::Request::default().basis))]
        basis: BasisArg,
        /// Prove the critical points and the algorithmic singular points too (interval
        /// branch-and-prune with the Krawczyk test; a revolute base; the algorithmic points
        /// of position tasks only): every
        /// point in a box proven to hold exactly one, the critical points' Morse indices
        /// proven, the rest of the θ1-quotient proven free of them; each system's search
        /// stops after SECONDS (`--certify=60`; default 300, the library's), and what is left undecided
        /// is said (the separate check that follows takes up to about as long again).
        #[arg(long, value_name = "SECONDS", num_args = 0..=1, require_equals = true, value_parser = finite)]
        certify: Option<Option<f64>>,
        /// Stop after SECONDS: the stages still to come (tracking from the starts not yet
        /// tracked, the maps, the SFS, the certificate) are skipped and the one under way
        /// is stopped (a run ends with the outcome `time_limit`), and study.json is a
        /// partial record whose `partial` says what was not done. The critical points are
        /// always found.
        #[arg(long, value_name = "SECONDS", value_parser = finite, allow_hyphen_values = true)]
        time_limit: Option<f64>,
        /// Skip the runs' animations (GIF).
        #[arg(long)]
        no_animations: bool,
        /// Frames per animation: fewer are quicker to write (GIF encoding is most of
        /// `analyze`'s time on small arms).
        #[arg(long, default_value_t = analyze::FRAMES_DEFAULT)]
        frames: usize,
        /// No progress bars.
        #[arg(short, long)]
        quiet: bool,
    },
    /// Sweep link lengths: per design, the SFS fraction and whether the two-stage method completes the circle (CSV).
    #[command(
        after_help = "Example:\n  nullspace sweep examples/paper.toml --link 1=2.5:3.5:5 --link 3=1.5:2.5:5 --out sweep.csv\n\nLinks not swept keep their value from the description; designs run in parallel."
    )]
    Sweep {
        /// The arm (TOML, or a planar chain in a .urdf file): any arm `analyze` takes.
        arm: PathBuf,
        /// Which chain of a .urdf arm.
        #[command(flatten)]
        urdf: UrdfArgs,
        /// A range for link K (1-based): COUNT evenly spaced lengths from LO to HI. Repeatable.
        #[arg(long = "link", value_name = "K=LO:HI:COUNT", value_parser = link_range, required = true)]
        links: Vec<LinkRange>,
        /// The target x0 = x_d(0) of the two-stage method is the circle's start; the circle as in `analyze`.
        #[arg(long, value_name = "R,C", default_value = "1,3", value_parser = circle, allow_hyphen_values = true)]
        circle: (f64, f64),
        /// For a pose task, the orientation held along the circle \[rad\].
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        phi: f64,
        /// Side of the θ2–θ3 grid for the SFS fraction (three revolute joints, position
        /// task); otherwise GRID² quasi-Monte Carlo samples of the θ1-quotient.
        #[arg(long, default_value_t = sweep::Request::default().grid)]
        grid: usize,
        /// Output CSV file (written atomically).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// No progress bar.
        #[arg(short, long)]
        quiet: bool,
    },
    /// Optimise the design for a task: link lengths, offsets or parameters within bounds,
    /// maximising an objective of the two-stage method, the invertible workspace and the SFS.
    #[command(
        after_help = "Example:\n  nullspace optimize examples/paper.toml --vary a2=1.5:3.5 --vary a3=1:3 --objective two_stage_margin --circle 1,3 --out opt\n\nObjectives: two_stage_margin, invertible_range, sfs_fraction, or a weighted sum such as\n\"two_stage_margin + 0.1 * sfs_fraction\". Writes optimum.toml, trace.csv, the objective's\nfigure over the first two variables, and the optimum's study (study/)."
    )]
    Optimize {
        /// The arm (TOML, or a planar chain in a .urdf file): any arm `analyze` takes.
        arm: PathBuf,
        /// Which chain of a .urdf arm.
        #[command(flatten)]
        urdf: UrdfArgs,
        /// A design variable and its bounds: a link length aK, an offset thetaK (K from 1,
        /// as in the TOML) or a parameter of the description. Repeatable.
        #[arg(long, value_name = "NAME=LO:HI", required = true)]
        vary: Vec<String>,
        /// What to maximise: an objective or a weighted sum of them.
        #[arg(long, default_value = "two_stage_margin")]
        objective: String,
        /// The task: a circle of radius R centred at (C, 0) (Eq. 18).
        #[arg(long, value_name = "R,C", default_value = "1,3", value_parser = circle, conflicts_with = "line", allow_hyphen_values = true)]
        circle: (f64, f64),
        /// The task: a straight line from (X0, Y0) to (X1, Y1) instead of the circle.
        #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = line, allow_hyphen_values = true)]
        line: Option<[f64; 4]>,
        /// For a pose task, the orientation held along the path \[rad\].
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        phi: f64,
        /// At most this total length Σ|a_i|.
        #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
        max_total_length: Option<f64>,
        /// For an all-revolute arm, only designs whose reach Σ|a_i| holds the whole path.
        #[arg(long)]
        within_reach: bool,
        /// Nelder–Mead runs, each from its own Halton point of the box (in parallel).
        #[arg(long, default_value_t = optimize::Request::default().restarts)]
        restarts: usize,
        /// Iterations per run, at most.
        #[arg(long, default_value_t = optimize::Request::default().iterations)]
        iterations: u64,
        /// The first Halton point of the runs' starts: another seed, other starts.
        #[arg(long, default_value_t = optimize::Request::default().seed)]
        seed: usize,
        /// Side of the SFS grid (or √ of its Halton samples) per design.
        #[arg(long, default_value_t = optimize::Request::default().task.grid)]
        grid: usize,
        /// How to search: `nelder-mead` (any objective) or `gradient` (L-BFGS on the exact
        /// design gradient, for the differentiable objective `start_h`).
        #[arg(long, value_enum, default_value_t = MethodArg::NelderMead)]
        method: MethodArg,
        /// Side of the objective's figure over the first two variables (0: no figure).
        #[arg(long, default_value_t = 12)]
        figure_grid: usize,
        /// Skip the optimum's study.
        #[arg(long)]
        no_study: bool,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// No progress bars.
        #[arg(short, long)]
        quiet: bool,
    },
}

/// `--method`: how `optimize` searches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Nelder–Mead, derivative-free.
    NelderMead,
    /// L-BFGS on the design gradient.
    Gradient,
}

/// `--starts`: which critical points a study tracks from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StartsArg {
    /// Every critical point.
    All,
    /// The maxima only.
    Maxima,
}

/// `--basis`: the null basis of the extended Jacobian method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BasisArg {
    /// The largest m×m minor as pivot: a basis wherever J has full rank.
    Pivoted,
    /// The paper's fixed pivot J_m (the first m columns).
    Adjugate,
}

impl BasisArg {
    /// The flag's value for a basis (the default is the request's, not written here).
    pub fn of(basis: nullspace_runtime::NullBasis) -> Self {
        match basis {
            nullspace_runtime::NullBasis::Adjugate => Self::Adjugate,
            // the flag offers the two bases of full rank where the method runs; a test
            // checks that the request's default comes back unchanged
            _ => Self::Pivoted,
        }
    }
}

fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not finite"))
    }
}

fn pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected two numbers as A,B, got `{s}`"))?;
    Ok((finite(a)?, finite(b)?))
}

/// Comma-separated finite numbers.
fn numbers(s: &str) -> Result<Vec<f64>, String> {
    s.split(',').map(finite).collect()
}

/// A configuration θ: one number per joint.
///
/// # Example
/// ```
/// use clap::Parser;
/// use nullspace_cli::args::{Cli, Command};
/// let cli = Cli::try_parse_from(["nullspace", "eval", "arm.toml", "--q", "0,-1.5,2"]).unwrap();
/// let Command::Eval { q, .. } = cli.command else { panic!() };
/// assert_eq!(q.0, [0.0, -1.5, 2.0]);
/// assert!(Cli::try_parse_from(["nullspace", "eval", "arm.toml", "--q", "0,x"]).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration(pub Vec<f64>);

fn configuration(s: &str) -> Result<Configuration, String> {
    numbers(s).map(Configuration)
}

/// A target: (x, y), or (x, y, φ) for a pose task.
///
/// # Example
/// ```
/// use clap::Parser;
/// use nullspace_cli::args::{Cli, Command};
/// let cli = Cli::try_parse_from(["nullspace", "analyze", "arm.toml", "--target", "1,2,0.5", "--out", "o"]).unwrap();
/// let Command::Analyze { target, .. } = cli.command else { panic!() };
/// assert_eq!(target.unwrap().0, [1.0, 2.0, 0.5]);
/// assert!(Cli::try_parse_from(["nullspace", "analyze", "arm.toml", "--target", "1,x", "--out", "o"]).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Target(pub Vec<f64>);

fn target(s: &str) -> Result<Target, String> {
    numbers(s).map(Target)
}

fn line(s: &str) -> Result<[f64; 4], String> {
    let v = numbers(s)?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(format!("expected X0,Y0,X1,Y1, got `{s}`"));
    };
    Ok([x0, y0, x1, y1])
}

fn slice(s: &str) -> Result<[usize; 2], String> {
    let parts: Vec<&str> = s.split(',').collect();
    let [Ok(j), Ok(k)] = parts[..]
        .iter()
        .map(|p| p.trim().parse::<usize>())
        .collect::<Vec<_>>()[..]
    else {
        return Err(format!("expected two joint numbers J,K, got `{s}`"));
    };
    Ok([j, k])
}

fn circle(s: &str) -> Result<(f64, f64), String> {
    pair(s)
}

fn link_range(s: &str) -> Result<LinkRange, String> {
    let err = || format!("expected K=LO:HI:COUNT (e.g. 2=1.5:3.5:9), got `{s}`");
    let (k, range) = s.split_once('=').ok_or_else(err)?;
    let parts: Vec<&str> = range.split(':').collect();
    let [lo, hi, count] = parts[..] else {
        return Err(err());
    };
    let link: usize = k
        .trim()
        .parse()
        .map_err(|_| format!("link index `{k}` is not a positive integer"))?;
    let count: usize = count
        .trim()
        .parse()
        .map_err(|_| format!("count `{count}` is not a positive integer"))?;
    LinkRange::new(link, finite(lo)?, finite(hi)?, count)
}
