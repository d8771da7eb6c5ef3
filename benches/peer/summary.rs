//! The ratios of this run, read back from criterion's estimates once every group has
//! finished: ours against each peer, and against the trig floor. A figure older than
//! the run (a filtered run leaves the others' files behind) is not shown.

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};
use std::time::{Instant, SystemTime};

/// When the run started: figures older than this are another run's.
static STARTED: OnceLock<SystemTime> = OnceLock::new();

/// Marks the start of the run.
pub fn start() {
    STARTED.get_or_init(SystemTime::now);
}

fn started() -> SystemTime {
    *STARTED.get_or_init(SystemTime::now)
}

/// Paired ratios measured so far: (row, column, ours / theirs).
static PAIRED: Mutex<Vec<(String, &'static str, f64)>> = Mutex::new(Vec::new());

/// Ours over theirs from interleaved rounds: each round times a block of calls of each
/// (the order alternating), and the ratio is the median over rounds of the two blocks'
/// times. Both sides see the same moments of a shared, noisy machine, so the ratio
/// holds where criterion's medians, taken minutes apart, do not.
///
/// Only for an arm whose criterion benchmark `row/function/n` ran in this run, so a
/// filtered run pairs what it measures.
pub fn paired(
    (row, function, n): (&str, &str, usize),
    column: &'static str,
    mut ours: impl FnMut(),
    mut theirs: impl FnMut(),
) {
    if median(row, function, n, started()).is_none() {
        return;
    }
    let block = |f: &mut dyn FnMut(), calls: u32| {
        let t = Instant::now();
        for _ in 0..calls {
            f();
        }
        t.elapsed().as_secs_f64()
    };
    // calls per block: about 20 µs of ours
    let probe = block(&mut ours, 100) / 100.0;
    let calls = ((20e-6 / probe.max(1e-9)) as u32).clamp(1, 10_000);
    let mut ratios: Vec<f64> = (0..301)
        .map(|round| {
            let (a, b) = if round % 2 == 0 {
                let a = block(&mut ours, calls);
                (a, block(&mut theirs, calls))
            } else {
                let b = block(&mut theirs, calls);
                (block(&mut ours, calls), b)
            };
            a / b
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    PAIRED
        .lock()
        .unwrap()
        .push((row.into(), column, ratios[ratios.len() / 2]));
}

/// Where criterion writes (its own rule: CRITERION_HOME, else the target directory).
fn root() -> PathBuf {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return home.into();
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target"));
    target.join("criterion")
}

/// The median [ns] of `group/function/n` when this run measured it.
fn median(group: &str, function: &str, n: usize, since: SystemTime) -> Option<f64> {
    let file = root().join(format!("{group}/{function}/{n}/new/estimates.json"));
    let fresh = file.metadata().and_then(|m| m.modified()).ok()? >= since;
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).ok()?).ok()?;
    fresh.then(|| json["median"]["point_estimate"].as_f64())?
}

/// Prints one row per arm that this run measured.
pub fn print() {
    let since = started();
    let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => format!("{:.2}", a / b),
        _ => "–".into(),
    };
    let mut rows = Vec::new();
    for (task, sizes) in [
        ("position", &[3, 4, 6, 7, 8, 10, 12][..]),
        ("pose", &[4, 6, 7, 8, 10, 12]),
    ] {
        for &n in sizes {
            let group = format!("{task}_{n}");
            let m = |f: &str| median(&group, f, n, since);
            let Some(bundle) = m("generated_bundle") else {
                continue;
            };
            rows.push(format!(
                "| {task} | {n} | {bundle:.0} | {} | {} | {} | {} |",
                ratio(Some(bundle), m("casadi_bundle")),
                ratio(m("generated_jacobian"), m("pinocchio_jacobian")),
                ratio(
                    m("generated_jacobian_hessians"),
                    m("pinocchio_jacobian_hessians")
                ),
                ratio(Some(bundle), m("trig_floor")),
            ));
        }
    }
    lanes(since, &ratio);
    print_paired();
    table(
        "Ratios of this run (criterion medians; – where a peer or a figure is absent)",
        &[
            "task",
            "n",
            "bundle [ns]",
            "bundle / CasADi",
            "J / Pinocchio J",
            "(J, ∇²F) / Pinocchio",
            "bundle / trig",
        ],
        &rows,
    );
}

/// A markdown table under its title, unless it has no rows.
fn table(title: &str, header: &[&str], rows: &[String]) {
    if rows.is_empty() {
        return;
    }
    println!("\n{title}:\n");
    println!("| {} |", header.join(" | "));
    println!("|{}", "---|".repeat(header.len()));
    for row in rows {
        println!("{row}");
    }
}

/// Lanes against scalar per configuration: (time of one F64x4 call / 4) / one f64 call.
fn lanes(since: SystemTime, ratio: &dyn Fn(Option<f64>, Option<f64>) -> String) {
    let methods = [
        "bundle",
        "jacobian",
        "manipulability_hessian",
        "optimality_constraint",
    ];
    let mut rows = Vec::new();
    for n in [3, 7, 12] {
        let group = format!("lanes_{n}");
        let cells: Vec<String> = methods
            .iter()
            .map(|m| {
                let wide = median(&group, &format!("lanes_{m}"), n, since).map(|t| t / 4.0);
                ratio(wide, median(&group, &format!("scalar_{m}"), n, since))
            })
            .collect();
        if cells.iter().any(|c| c != "–") {
            rows.push(format!("| {n} | {} |", cells.join(" | ")));
        }
    }
    table(
        "Lanes per configuration over scalar (below 1: the lanes gain)",
        &["n", "bundle", "J", "∇²H", "(g, y)"],
        &rows,
    );
}

/// The paired ratios, one row per arm.
fn print_paired() {
    let paired = PAIRED.lock().unwrap();
    let columns = first_seen(paired.iter().map(|p| p.1));
    let arms = first_seen(paired.iter().map(|p| p.0.as_str()));
    let rows: Vec<String> = arms
        .iter()
        .map(|arm| {
            let cells: Vec<String> = columns
                .iter()
                .map(|c| {
                    paired
                        .iter()
                        .find(|p| p.0 == *arm && p.1 == *c)
                        .map_or("–".into(), |p| format!("{:.2}", p.2))
                })
                .collect();
            format!("| {arm} | {} |", cells.join(" | "))
        })
        .collect();
    let header: Vec<&str> = std::iter::once("arm").chain(columns).collect();
    table(
        "Paired ratios, ours / theirs (median of 301 interleaved rounds; – where not measured)",
        &header,
        &rows,
    );
}

/// Each distinct item once, in the order first met.
fn first_seen<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen = std::collections::HashSet::new();
    items.filter(|x| seen.insert(*x)).collect()
}
