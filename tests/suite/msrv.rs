//! The minimum supported Rust version (`rust-version` in Cargo.toml) holds for the
//! whole dependency graph: no package in Cargo.lock declares a newer one. (Uses of
//! std APIs newer than it are caught by clippy's `incompatible_msrv` lint in CI.)

use std::process::Command;

/// "1.89" and "1.89.0" alike as [1, 89, 0].
fn version(v: &str) -> [u32; 3] {
    let mut out = [0; 3];
    for (o, p) in out.iter_mut().zip(v.split('.')) {
        *o = p.parse().unwrap_or(0);
    }
    out
}

#[test]
fn no_dependency_needs_a_newer_rust_than_ours() {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ours = version(env!("CARGO_PKG_RUST_VERSION"));
    let packages = meta["packages"].as_array().unwrap();
    assert!(packages.len() > 50, "the whole graph is listed");
    let newer: Vec<String> = packages
        .iter()
        .filter_map(|p| {
            let rv = p["rust_version"].as_str()?;
            (version(rv) > ours).then(|| format!("{} {} needs {rv}", p["name"], p["version"]))
        })
        .collect();
    assert!(
        newer.is_empty(),
        "MSRV {}: {newer:?}",
        env!("CARGO_PKG_RUST_VERSION")
    );
}
