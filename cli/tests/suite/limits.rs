//! The command line's bounds: a study cut short by `--time-limit` is a partial record
//! that says what it lacks, and a map beyond any machine's memory is refused with its
//! estimate before anything runs.

use super::commands::{bin, root, run, scratch};

#[test]
fn a_time_limit_writes_a_partial_record() {
    let dir = scratch("time-limit");
    let four = root().join("examples/four_r.toml");
    let (rc, out, err) = run(bin()
        .arg("analyze")
        .arg(&four)
        .args([
            "--time-limit",
            "0.000001",
            "--grid",
            "16",
            "--no-animations",
            "-q",
            "--out",
        ])
        .arg(&dir));
    assert_eq!(rc, 0, "{err}");
    assert!(
        out.contains("Partial: the time limit of 0.000001 s was reached; not done: tracking from"),
        "{out}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("study.json")).unwrap()).unwrap();
    let partial = &json["partial"];
    assert_eq!(partial["time_limit"], 0.000001);
    let not_done: Vec<&str> = partial["not_done"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(not_done[0].starts_with("tracking from"), "{not_done:?}");
    assert!(not_done.iter().any(|d| d.contains("SFS")), "{not_done:?}");
    // every critical point, no run
    assert!(!json["critical_points"].as_array().unwrap().is_empty());
    assert!(json["tracking"].as_array().unwrap().is_empty());
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("id=\"partial\""));
    // without a limit the record says it is whole
    let whole = scratch("time-limit-none");
    let (rc, _, err) = run(bin()
        .arg("analyze")
        .arg(&four)
        .args([
            "--grid",
            "16",
            "--no-animations",
            "-q",
            "--starts",
            "maxima",
            "--out",
        ])
        .arg(&whole));
    assert_eq!(rc, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join("study.json")).unwrap()).unwrap();
    assert!(json["partial"].is_null());
}

#[test]
fn bounds_are_refused_before_the_work() {
    let dir = scratch("bounds");
    let paper = root().join("examples/paper.toml");
    for (args, rc, says) in [
        (
            &["--time-limit", "-1"][..],
            64,
            "--time-limit: -1 is not a positive number of seconds",
        ),
        (
            &["--time-limit", "0"][..],
            64,
            "--time-limit: 0 is not a positive number of seconds",
        ),
        (
            &["--grid", "16384"][..],
            64,
            "--grid: 16384 is not in 8..=4096 (a 16384² map would need about 19.3 GB of memory)",
        ),
    ] {
        let (code, _, err) = run(bin()
            .arg("analyze")
            .arg(&paper)
            .args(args)
            .arg("--out")
            .arg(dir.join("out")));
        assert_eq!(code, rc, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!dir.join("out").exists(), "{args:?}");
    }
}
