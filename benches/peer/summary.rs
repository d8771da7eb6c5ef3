//! The ratios of this run, read back from criterion's estimates once every group has
//! finished: ours against each peer, and against the trig floor. A figure older than
//! the run (a filtered run leaves the others' files behind) is not shown.

use std::path::PathBuf;
use std::time::SystemTime;

/// Where criterion writes (its own rule: CRITERION_HOME, else the target directory).
fn root() -> PathBuf {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return home.into();
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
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
pub fn print(since: SystemTime) {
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
    if rows.is_empty() {
        return;
    }
    println!("\nRatios of this run (criterion medians; – where a peer or a figure is absent):\n");
    println!(
        "| task | n | bundle [ns] | bundle / CasADi | J / Pinocchio J | (J, ∇²F) / Pinocchio | bundle / trig |"
    );
    println!("|---|---|---|---|---|---|---|");
    for row in rows {
        println!("{row}");
    }
}
