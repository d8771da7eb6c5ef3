//! The `nullspace` binary end to end: outputs on good input; on bad input a message
//! with the location, a non-zero exit and no output file, partial or whole.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub(crate) fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_nullspace"))
}

pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh directory under the target dir for one test.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub(crate) fn run(cmd: &mut Command) -> (i32, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().unwrap();
    (
        status.code().unwrap_or(-1),
        String::from_utf8_lossy(&stdout).into_owned(),
        String::from_utf8_lossy(&stderr).into_owned(),
    )
}

const THREE: &str = "[[joint]]\nkind = \"revolute\"\na = 1.0\n";

/// Each bad description: its text, the exit code and what stderr must say.
#[test]
fn bad_descriptions_are_located_and_refused() {
    let dir = scratch("bad");
    let cases: &[(&str, String, i32, &str)] = &[
        ("syntax", "[[joint]\nkind = 1\n".into(), 65, ":1:"),
        (
            "unknown-key",
            format!("{THREE}lenght = 2\n"),
            65,
            "unknown field `lenght`",
        ),
        (
            "unknown-top-key",
            format!("tsk = \"pose\"\n{THREE}"),
            65,
            "unknown field `tsk`",
        ),
        (
            "unknown-kind",
            "[[joint]]\nkind = \"revolut\"\na = 1.0\n".repeat(3),
            65,
            ":2:8: unknown joint kind `revolut`",
        ),
        (
            "nan",
            format!("{THREE}{THREE}[[joint]]\nkind = \"revolute\"\na = nan\n"),
            65,
            ":9:5: joint 2: link length a = NaN is not finite",
        ),
        (
            "inf-theta",
            format!("{THREE}{THREE}{THREE}theta = inf\n"),
            65,
            "joint 2: theta = inf is not finite",
        ),
        (
            "bool",
            format!("{THREE}{THREE}[[joint]]\nkind = \"revolute\"\na = true\n"),
            65,
            "expected a number, or the name of a parameter",
        ),
        (
            "too-few",
            format!("task = \"pose\"\n{THREE}{THREE}{THREE}"),
            65,
            ":1:8: a pose task has 3 coordinates",
        ),
        ("too-many", THREE.repeat(17), 65, "at most 16 joints"),
        (
            "bad-task",
            format!("task = \"orientation\"\n{}", THREE.repeat(3)),
            65,
            ":1:8: unknown task",
        ),
        (
            "bad-param-name",
            format!(
                "{}[[joint]]\nkind = \"revolute\"\na = \"2x\"\n",
                THREE.repeat(2)
            ),
            65,
            "not a Rust identifier",
        ),
        (
            "unused-param",
            format!("{}[parameters]\nl9 = 1.0\n", THREE.repeat(3)),
            65,
            "parameter `l9` is not used",
        ),
        (
            "bad-name",
            format!("name = \"my arm\"\n{}", THREE.repeat(3)),
            65,
            ":1:8: `my arm` is not a Rust identifier",
        ),
    ];
    for (name, text, code, says) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.join(format!("{name}.rs"));
        let (rc, _, err) = run(bin().arg("codegen").arg(&path).arg("-o").arg(&out));
        assert_eq!(rc, *code, "{name}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(says),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!out.exists(), "{name}: output written");
    }
}

#[test]
fn unreadable_input_and_unwritable_output_are_refused() {
    let dir = scratch("io");
    let (rc, _, err) = run(bin().arg("codegen").arg(dir.join("missing.toml")));
    assert_eq!(rc, 66, "{err}");
    assert!(err.contains("cannot read"));

    let paper = root().join("examples/paper.toml");
    let out = dir.join("no/such/dir/arm.rs");
    let (rc, _, err) = run(bin().arg("codegen").arg(&paper).arg("-o").arg(&out));
    assert_eq!(rc, 73, "{err}");
    assert!(err.contains("cannot write"));
    assert!(
        std::fs::read_dir(&dir).unwrap().count() == 0,
        "nothing left behind"
    );

    // An output directory that is a file.
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    let (rc, _, err) = run(bin()
        .args(["analyze", "-q", "--no-animations", "--grid", "8"])
        .arg(&paper)
        .arg("--out")
        .arg(&file));
    assert_eq!(rc, 73, "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn usage_errors_and_help() {
    let paper = root().join("examples/paper.toml");
    let (rc, out, _) = run(bin().arg("--help"));
    assert_eq!(rc, 0);
    assert!(out.contains("Examples:") && out.contains("nullspace analyze"));
    // the rustdoc of the argument struct is not help text
    assert!(!out.contains("```") && !out.contains("use clap"), "{out}");
    assert!(out.contains("Closed-form solvers"), "{out}");
    // what clap cannot parse: exit 2 with its usage
    for args in [
        vec!["analyze", "--circle", "-1", "--out", "x"],
        vec!["analyze", "--grid", "many", "--out", "x"],
        vec!["analyze", "--target", "2,y", "--out", "x"],
        vec!["sweep", "--link", "1=3:2:4", "--out", "x.csv"],
        vec!["sweep", "--out", "x.csv"],
        vec!["frobnicate"],
    ] {
        let (rc, _, err) = run(bin().args(&args[..1]).arg(&paper).args(&args[1..]));
        assert_eq!(rc, 2, "{args:?}: {err}");
        assert!(err.contains("error:"), "{args:?}: {err}");
    }
    // what the request refuses: exit 64, named by its flag, before anything is written
    for (args, message) in [
        (
            vec!["analyze", "--circle", "-1,3", "--out", "x"],
            "--circle: (-1, 3): the radius must be positive",
        ),
        (
            vec!["analyze", "--grid", "2", "--out", "x"],
            "--grid: 2 is not in 8..=4096",
        ),
        (
            vec!["analyze", "--target", "2", "--out", "x"],
            "--target: 1 coordinate, but a position task has 2",
        ),
        (
            vec!["analyze", "--frames", "1", "--out", "x"],
            "--frames: 1 frames is not in 2..=960",
        ),
        (
            vec!["analyze", "--line", "1,1,1,1", "--out", "x"],
            "--line: [1.0, 1.0] to [1.0, 1.0]: the ends must be finite and distinct",
        ),
        (
            vec!["sweep", "--link", "4=1:2:2", "--out", "x.csv"],
            "--link: link 4: the arm has links 1 to 3",
        ),
        (
            vec![
                "sweep", "--link", "1=1:2:2", "--grid", "2000", "--out", "x.csv",
            ],
            "--grid: 2000 is not in 8..=1024",
        ),
        (
            vec![
                "sweep", "--link", "1=1:2:2", "--phi", "inf", "--out", "x.csv",
            ],
            "--phi: inf is not finite",
        ),
    ] {
        let (rc, _, err) = run(bin().args(&args[..1]).arg(&paper).args(&args[1..]));
        assert_eq!(rc, 64, "{args:?}: {err}");
        assert!(
            err.starts_with(&format!("error: {message}")),
            "{args:?}: {err}"
        );
        assert!(!root().join("x").exists() && !root().join("x.csv").exists());
    }
}

/// An arm description, joint by joint: (kind, a, theta).
fn arm_toml(task: &str, joints: &[(&str, f64, f64)]) -> String {
    let mut s = format!("task = \"{task}\"\n");
    for (kind, a, theta) in joints {
        s += &format!("[[joint]]\nkind = \"{kind}\"\na = {a}\ntheta = {theta}\n");
    }
    s
}

fn study_json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap()
}

/// Arms that are not the paper's: r = 2 (a 4R position arm), r = 1 with a prismatic
/// joint, r = 2 pose with a prismatic joint and parameters; each writes the study of
/// its own shape.
#[test]
fn analyze_takes_any_arm() {
    let dir = scratch("any-arm");
    let four_r = dir.join("four_r.toml");
    let r = ("revolute", 0.0);
    std::fs::write(
        &four_r,
        arm_toml(
            "position",
            &[
                (r.0, 1.2, 0.0),
                (r.0, 1.0, 0.0),
                (r.0, 0.8, 0.0),
                (r.0, 0.6, 0.0),
            ],
        ),
    )
    .unwrap();
    let (rc, out, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--circle",
            "0.3,2.0",
            "--grid",
            "16",
        ])
        .arg(&four_r)
        .arg("--out")
        .arg(dir.join("four_r")));
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("θ4") && out.contains("saddle"), "{out}");
    let json = study_json(&dir.join("four_r"));
    assert_eq!(json["arm"], serde_json::json!({"n": 4, "m": 2, "r": 2}));
    let points = json["critical_points"].as_array().unwrap();
    assert!(points.len() > 4);
    for p in points {
        assert_eq!(p["theta"].as_array().unwrap().len(), 4);
        assert_eq!(p["curvature_eigenvalues"].as_array().unwrap().len(), 2);
        assert!(p.get("curvature").is_none(), "curvature is for r = 1");
    }
    // the surface is meshed, and the Morse count of its critical points matches χ
    for c in json["components"].as_array().unwrap() {
        assert_eq!(c["dimension"], 2);
        assert!(c["mesh"]["closed"].as_bool().unwrap(), "{c}");
        assert_eq!(c["euler_characteristic"], c["morse_sum"], "{c}");
        // and against the polygon space's Betti numbers: (1.2, 1, 0.8, 0.6, 1.7)
        assert_eq!(c["betti"], serde_json::json!([1, 4, 1]), "{c}");
        assert_eq!(c["check"], "consistent with the topology", "{c}");
        let counts: Vec<u64> = c["index_counts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert!(
            counts[0] >= 1 && counts[1] >= 4 && counts[2] >= 1,
            "{counts:?}"
        );
    }
    assert!(
        out.contains("component 0: Betti numbers (1, 4, 1), critical points by index"),
        "{out}"
    );
    let search = &json["algorithmic_search"];
    assert!(
        search["converged"].as_bool().unwrap() && search["rounds"].as_u64().unwrap() >= 3,
        "{search}"
    );
    // no map for n = 4: the SFS fraction of the whole quotient torus, with its interval
    let (p, hw) = (
        json["sfs_fraction"].as_f64().unwrap(),
        json["sfs_half_width"].as_f64().unwrap(),
    );
    assert!(p > 0.0 && p < 1.0 && hw > 0.0 && hw < 0.05, "{p} ± {hw}");
    let alg = json["algorithmic_singular_points"].as_array().unwrap();
    assert!(
        !alg.is_empty()
            && alg
                .iter()
                .all(|a| a["theta"].as_array().unwrap().len() == 3)
    );
    // every outcome class occurs for this r = 2 arm on this circle
    let outcomes: Vec<&str> = json["tracking"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["outcome"].as_str().unwrap())
        .collect();
    for o in [
        "completed",
        "algorithmic_singularity",
        "kinematic_singularity",
    ] {
        assert!(outcomes.contains(&o), "{o} missing: {outcomes:?}");
    }
    // a θ2–θ3 slice through the global maximum, and the surface coloured by H
    for f in ["fig3_sfs", "manifold", "fig4_trajectories"] {
        assert!(dir.join(format!("four_r/{f}.png")).exists(), "{f}");
    }
    assert!(out.contains("θ2–θ3 slice through start #0"), "{out}");

    // r = 1 with a prismatic joint: traced loops, each passing the Morse check
    let rpr = dir.join("rpr.toml");
    std::fs::write(
        &rpr,
        arm_toml(
            "position",
            &[
                ("revolute", 1.0, 0.0),
                ("prismatic", 0.8, 0.3),
                ("revolute", 0.6, 0.0),
            ],
        ),
    )
    .unwrap();
    let (rc, _, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--circle",
            "0.3,1.8",
            "--grid",
            "16",
        ])
        .arg(&rpr)
        .arg("--out")
        .arg(dir.join("rpr")));
    assert_eq!(rc, 0, "{err}");
    let json = study_json(&dir.join("rpr"));
    let components = json["components"].as_array().unwrap();
    assert!(!components.is_empty());
    for c in components {
        assert_eq!(c["dimension"], 1);
        assert_eq!(c["morse_sum"], c["euler_characteristic"], "{c}");
        // a prismatic joint: no polygon space, and the record says so
        assert!(c["betti"].is_null(), "{c}");
        let check = c["check"].as_str().unwrap();
        assert!(check.starts_with("unchecked: a prismatic joint"), "{check}");
    }

    // a pose arm (r = 2) with a prismatic joint and parameters, on a line
    let pose = root().join("commands/tests/data/pose_arm.toml");
    let (rc, out, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--target",
            "1.4,0.9,0.6",
            "--line",
            "1.4,0.9,1.1,1.2",
        ])
        .arg(&pose)
        .arg("--out")
        .arg(dir.join("pose")));
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("x = (1.4, 0.9, 0.6)"), "{out}");
    let json = study_json(&dir.join("pose"));
    assert_eq!(json["arm"]["r"], 2);
    assert_eq!(json["meta"]["options"]["phi"], 0.6);
}

/// What the study cannot take is refused up front, with the file named.
#[test]
fn analyze_and_sweep_refuse_what_they_cannot_take() {
    let dir = scratch("unsupported");
    let eight = dir.join("eight.toml");
    std::fs::write(&eight, THREE.repeat(8)).unwrap();
    let (rc, _, err) = run(bin()
        .arg("analyze")
        .arg(&eight)
        .arg("--out")
        .arg(dir.join("out")));
    assert_eq!(rc, 65, "{err}");
    assert!(err.contains("up to 7 joints"), "{err}");
    assert!(!dir.join("out").exists());
    let pose = root().join("commands/tests/data/pose_arm.toml");
    let (rc, _, err) = run(bin()
        .arg("analyze")
        .arg(&pose)
        .args(["--target", "1,2,3,4", "--out"])
        .arg(dir.join("out")));
    assert_eq!(rc, 64, "{err}");
    assert!(
        err.contains("--target: 4 coordinates, but a pose task has 3: give (x, y) or (x, y, φ)"),
        "{err}"
    );
    assert!(!dir.join("out").exists());
    let (rc, _, err) = run(bin()
        .arg("sweep")
        .arg(&eight)
        .args(["--link", "1=0.5:1:2", "--out"])
        .arg(dir.join("s.csv")));
    assert_eq!(rc, 65, "{err}");
    assert!(err.contains("up to 7 joints"), "{err}");
    assert!(!dir.join("s.csv").exists());
    let four = dir.join("four.toml");
    std::fs::write(&four, THREE.repeat(4)).unwrap();
    let (rc, _, err) = run(bin()
        .arg("analyze")
        .arg(&four)
        .args(["--slice", "2,5", "--out"])
        .arg(dir.join("out")));
    assert_eq!(rc, 64, "{err}");
    assert!(
        err.contains("slice needs two distinct revolute joints"),
        "{err}"
    );
    let (rc, _, err) = run(bin()
        .arg("analyze")
        .arg(&four)
        .args(["--slice", "1,2", "--out"])
        .arg(dir.join("out")));
    assert_eq!(rc, 64, "{err}");
    assert!(
        err.contains(
            "--slice: 1,2: the map's slice needs two distinct revolute joints among 2..=4"
        ),
        "{err}"
    );
}

/// `sweep` takes arms that are not the paper's: a 4R position arm (r = 2) and a 4R pose
/// arm, whose SFS fractions are quasi-Monte Carlo estimates with their intervals.
#[test]
fn sweep_takes_any_arm() {
    let dir = scratch("sweep-any");
    let r = ("revolute", 0.0);
    for (name, task, joints, circle, extra) in [
        (
            "four_r",
            "position",
            [
                (r.0, 1.2, 0.0),
                (r.0, 1.0, 0.0),
                (r.0, 0.8, 0.0),
                (r.0, 0.6, 0.0),
            ],
            "0.3,2.0",
            vec![],
        ),
        (
            "pose",
            "pose",
            [
                (r.0, 1.0, 0.0),
                (r.0, 1.0, 0.0),
                (r.0, 0.7, 0.0),
                (r.0, 0.4, 0.0),
            ],
            "0.3,1.8",
            vec!["--phi", "0.3"],
        ),
    ] {
        let arm = dir.join(format!("{name}.toml"));
        std::fs::write(&arm, arm_toml(task, &joints)).unwrap();
        let csv = dir.join(format!("{name}.csv"));
        let (rc, out, err) = run(bin()
            .args([
                "sweep",
                "-q",
                "--link",
                "2=0.8:1.0:2",
                "--grid",
                "32",
                "--circle",
                circle,
            ])
            .args(&extra)
            .arg(&arm)
            .arg("--out")
            .arg(&csv));
        assert_eq!(rc, 0, "{err}");
        assert!(out.starts_with("2 designs"), "{out}");
        let text = std::fs::read_to_string(&csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert!(lines[0].starts_with("design,a1,a2,a3,a4,sfs_fraction,sfs_half_width,"));
        for l in &lines[1..] {
            let cols: Vec<&str> = l.split(',').collect();
            let (p, hw): (f64, f64) = (cols[5].parse().unwrap(), cols[6].parse().unwrap());
            assert!(p > 0.0 && p < 1.0 && hw > 0.0 && hw < 0.05, "{l}");
            assert_eq!(cols[8], "completed", "{l}");
        }
    }
}

#[test]
fn analyze_writes_the_study_and_figures() {
    let dir = scratch("analyze");
    let paper = root().join("examples/paper.toml");
    let (rc, out, err) = run(bin()
        .args([
            "analyze", "-q", "--target", "2,0", "--circle", "1,3", "--grid", "64", "--frames", "6",
        ])
        .arg(&paper)
        .arg("--out")
        .arg(&dir));
    assert_eq!(rc, 0, "{err}");
    assert!(
        out.contains("global max") && out.contains("Two-stage choice: start #0"),
        "{out}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    let points = json["critical_points"].as_array().unwrap();
    assert_eq!(points.len(), 12);
    assert!((points[0]["h"].as_f64().unwrap() - 8.6625).abs() < 1e-4);
    assert_eq!(json["tracking"].as_array().unwrap().len(), 24);
    assert_eq!(json["meta"]["design"]["joints"][1]["a"], 2.5);
    // the runs animated, one GIF per method, and inline in the report
    for m in ["extended_jacobian", "gradient_projection"] {
        let gif = std::fs::read(dir.join(format!("motion_{m}.gif"))).unwrap();
        assert!(gif.starts_with(b"GIF89a") && gif.len() > 2_000, "{m}");
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert_eq!(html.matches("data:image/gif;base64,").count(), 2);
    // and one animation per run
    for r in json["tracking"].as_array().unwrap() {
        let name = format!("{}_{}.gif", r["method"].as_str().unwrap(), r["start"]);
        let gif = std::fs::read(dir.join("motion").join(&name)).unwrap();
        assert!(gif.starts_with(b"GIF89a"), "{name}");
    }
    for f in ["fig2_mcl", "fig3_sfs", "fig4_trajectories", "task_space"] {
        for ext in ["png", "svg"] {
            let p = dir.join(format!("{f}.{ext}"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// A target out of reach, and the base (reachable, but H is constant on its manifold):
/// each a clear error and a non-zero exit, never an empty table.
#[test]
fn unreachable_and_degenerate_targets_are_errors() {
    let paper = root().join("examples/paper.toml");
    for (target, says) in [
        ("100,0", "target (100, 0) is not reachable"),
        ("7.6,0", "is not reachable"),
        ("0,0", "target (0, 0) is degenerate"),
    ] {
        let dir = scratch(&format!("target-{target}"));
        let (rc, out, err) = run(bin()
            .args([
                "analyze",
                "-q",
                "--no-animations",
                "--grid",
                "16",
                "--target",
                target,
            ])
            .arg(&paper)
            .arg("--out")
            .arg(dir.join("out")));
        assert_eq!(rc, 1, "{target}: {out}{err}");
        assert!(err.contains(says), "{target}: {err}");
        assert!(
            !out.contains("component(s)"),
            "{target}: printed a table: {out}"
        );
        assert!(!dir.join("out/study.json").exists());
    }
}

/// Every label comes from what ran: another circle and target than the paper's.
#[test]
fn figure_labels_follow_the_options() {
    let dir = scratch("labels");
    let paper = root().join("examples/paper.toml");
    let (rc, _, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--target",
            "3,0",
            "--circle",
            "0.5,3.5",
            "--grid",
            "32",
        ])
        .arg(&paper)
        .arg("--out")
        .arg(&dir));
    assert_eq!(rc, 0, "{err}");
    let svg = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let fig3 = svg("fig3_sfs.svg");
    assert!(fig3.contains("r = 0.5, c = 3.5"), "title of Fig. 3");
    assert!(!fig3.contains("r = 1, c = 3"));
    assert!(fig3.contains("|x| = 3 (start)") && fig3.contains("|x| = 4 (farthest"));
    assert!(svg("fig2_mcl.svg").contains("|x| = 1, 2, 3, 4, 5, 6, 7"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    assert_eq!(json["meta"]["options"]["path"]["circle"]["r"], 0.5);
    assert_eq!(json["meta"]["options"]["target"][0], 3.0);
    assert_eq!(json["meta"]["options"]["map_grid"], 32);
}

#[test]
fn sweep_writes_one_row_per_design() {
    let dir = scratch("sweep");
    let paper = root().join("examples/paper.toml");
    let csv = dir.join("sweep.csv");
    let (rc, out, err) = run(bin()
        .args([
            "sweep",
            "-q",
            "--link",
            "1=2.5:3.0:2",
            "--link",
            "3=0.5:2.0:2",
            "--grid",
            "16",
        ])
        .arg(&paper)
        .arg("--out")
        .arg(&csv));
    assert_eq!(rc, 0, "{err}");
    assert!(out.starts_with("4 designs"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "design,a1,a2,a3,sfs_fraction,sfs_half_width,two_stage_start_h,two_stage_outcome,two_stage_t_end,closed,error"
    );
    assert_eq!(lines.len(), 5);
    // The grid, in order: link 1 outer, link 3 inner; link 2 as described.
    let lengths: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(lengths, ["2.5", "2.5", "3", "3"]);
    assert!(
        lines[1..]
            .iter()
            .all(|l| l.split(',').nth(2) == Some("2.5"))
    );
    // The paper's design (3, 2.5, 2) completes the circle from the global maximum.
    let paper_row = lines.iter().find(|l| l.starts_with("3,3,2.5,2,")).unwrap();
    assert!(paper_row.contains(",completed,1,true,"), "{paper_row}");
}

/// `eval` on an arm that is not the paper's: the JSON's orthonormal Z is a null basis of
/// its J (J·Z = 0, ZᵀZ = I), and so is the table's Eq. 11 Z; g = Zᵀ∇H; the task Hessians
/// are (m, n, n) and symmetric; with --qd, J̇ is the central difference of J along θ̇
/// (from two more calls); bad input is refused with a usage error.
#[test]
fn eval_prints_every_quantity() {
    let dir = scratch("eval");
    let arm = dir.join("rprr.toml");
    std::fs::write(
        &arm,
        arm_toml(
            "position",
            &[
                ("revolute", 1.0, 0.0),
                ("prismatic", 0.8, 0.3),
                ("revolute", 0.8, 0.0),
                ("revolute", 0.6, 0.0),
            ],
        ),
    )
    .unwrap();
    let eval = |q: [f64; 4]| -> serde_json::Value {
        let q = q.map(|x| x.to_string()).join(",");
        let (rc, out, err) = run(bin()
            .args(["eval", "--q", &q, "--qd", "0.5,-0.3,1.0,0.2", "--json"])
            .arg(&arm));
        assert_eq!(rc, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let q = [0.1, 0.2, 0.5, -0.5];
    let v = eval(q);
    let m = |k: &str| -> Vec<Vec<f64>> { serde_json::from_value(v[k].clone()).unwrap() };
    let vector = |k: &str| -> Vec<f64> { serde_json::from_value(v[k].clone()).unwrap() };
    let (j, z, z11) = (m("jacobian"), m("orthonormal_null_basis"), m("null_basis"));
    let (grad, g) = (vector("criterion_gradient"), vector("g"));
    assert_eq!((j.len(), j[0].len(), z.len(), z[0].len()), (2, 4, 4, 2));
    for r in 0..2 {
        for c in 0..2 {
            let jz: f64 = (0..4).map(|k| j[r][k] * z[k][c]).sum();
            let jz11: f64 = (0..4).map(|k| j[r][k] * z11[k][c]).sum();
            let ztz: f64 = (0..4).map(|k| z[k][r] * z[k][c]).sum();
            assert!(jz.abs() < 1e-12 && jz11.abs() < 1e-12, "J·Z = {jz}, {jz11}");
            assert!(
                (ztz - f64::from(u8::from(r == c))).abs() < 1e-12,
                "ZᵀZ = {ztz}"
            );
        }
        let ztg: f64 = (0..4).map(|k| z[k][r] * grad[k]).sum();
        assert!((ztg - g[r]).abs() < 1e-12);
    }
    let hessians: Vec<Vec<Vec<f64>>> = serde_json::from_value(v["task_hessians"].clone()).unwrap();
    assert_eq!(
        (hessians.len(), hessians[0].len(), hessians[0][0].len()),
        (2, 4, 4)
    );
    assert!(
        hessians
            .iter()
            .all(|h| (0..4).all(|a| (0..4).all(|b| h[a][b] == h[b][a])))
    );
    let step = 1e-5;
    let qd = [0.5, -0.3, 1.0, 0.2];
    let at = |sign: f64| {
        let v = eval(std::array::from_fn(|k| q[k] + sign * step * qd[k]));
        serde_json::from_value::<Vec<Vec<f64>>>(v["jacobian"].clone()).unwrap()
    };
    let (plus, minus, jdot) = (at(1.0), at(-1.0), m("jacobian_dot"));
    for r in 0..2 {
        for c in 0..4 {
            let fd = (plus[r][c] - minus[r][c]) / (2.0 * step);
            assert!(
                (fd - jdot[r][c]).abs() < 1e-8,
                "J̇ = {}, by differences {fd}",
                jdot[r][c]
            );
        }
    }
    assert_eq!(v["undefined"], serde_json::json!([]));
    // stretched out, a 4R arm is singular: what divides by H is undefined, and said so
    let four_r = dir.join("four_r.toml");
    std::fs::write(&four_r, THREE.repeat(4)).unwrap();
    let (rc, out, _) = run(bin().args(["eval", "--q", "0,0,0,0"]).arg(&four_r));
    assert_eq!(rc, 0);
    assert!(
        out.contains("∇H (Eq. 6): undefined") && out.contains("kinematic singularity"),
        "{out}"
    );
    let (rc, _, err) = run(bin().args(["eval", "--q", "0,0"]).arg(&arm));
    assert_eq!(rc, 64, "{err}");
    assert!(err.contains("4 joints"), "{err}");
    let (rc, _, _) = run(bin().args(["eval", "--q", "0,inf,0,0"]).arg(&arm));
    assert_eq!(rc, 2);
}

/// A link length that names a parameter given no value: every command that evaluates the
/// arm refuses it the same way (exit 65, the parameter named, nothing written), and
/// `codegen`, whose output reads it from a struct field at run time, writes the code.
#[test]
fn a_parameter_without_a_value_is_refused_by_every_command_that_evaluates() {
    let dir = scratch("unvalued");
    for a in ["\"l1\"", "\"abc\""] {
        let arm = dir.join("arm.toml");
        std::fs::write(
            &arm,
            format!(
                "[[joint]]\nkind = \"revolute\"\na = {a}\n{}",
                "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(2)
            ),
        )
        .unwrap();
        let name = a.trim_matches('"');
        let out = dir.join("out");
        let csv = dir.join("sweep.csv");
        for args in [
            vec!["analyze", "-q", "--out", out.to_str().unwrap()],
            vec![
                "sweep",
                "-q",
                "--link",
                "2=1:2:2",
                "--out",
                csv.to_str().unwrap(),
            ],
            vec!["eval", "--q", "0,1,-1"],
        ] {
            let (rc, _, err) = run(bin().args(&args).arg(&arm));
            assert_eq!(rc, 65, "{args:?}: {err}");
            assert!(
                err.contains(&format!("parameter `{name}` has no value")),
                "{args:?}: {err}"
            );
            assert!(err.contains("arm.toml"), "{err}");
        }
        assert!(!out.exists() && !csv.exists());
        let rs = dir.join("arm.rs");
        let (rc, _, err) = run(bin().arg("codegen").arg(&arm).arg("-o").arg(&rs));
        assert_eq!(rc, 0, "{err}");
        assert!(std::fs::read_to_string(&rs).unwrap().contains(name));
    }
}

/// The four shapes that overflowed the stack (nesting, a long sum, a run of signs, a
/// chain of calls): at the bound on a criterion's size they work, one past it and at the
/// sizes that crashed they are located errors (exit 65) from every command, which writes
/// nothing.
#[test]
fn hostile_criteria_are_located_errors() {
    let dir = scratch("hostile");
    let joints = "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3);
    let arm = |name: &str, criterion: &str| {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, format!("criterion = \"{criterion}\"\n{joints}")).unwrap();
        p
    };
    let (depth, tokens) = (64, 1024);
    let at = [
        (
            "parens",
            format!("{}q[0]{}", "(".repeat(depth - 1), ")".repeat(depth - 1)),
        ),
        (
            "sum",
            format!("-q[0]{}", " + q[0]".repeat((tokens - 4) / 4)),
        ),
        ("minus", format!("{}q[0]", "-".repeat(tokens - 3))),
        (
            "sqrt",
            format!("-q[0]{}", ".sqrt()".repeat((tokens - 4) / 3)),
        ),
    ];
    for (name, c) in &at {
        let (rc, out, err) = run(bin()
            .args(["eval", "--q", "0.3,1.2,-0.7"])
            .arg(arm(name, c)));
        assert_eq!(rc, 0, "{name} at the bound: {err}");
        assert!(out.contains("H"), "{out}");
    }
    let past = [
        (
            "parens",
            format!("{}q[0]{}", "(".repeat(depth), ")".repeat(depth)),
            "nests",
        ),
        ("sum", format!("{} + 1", at[1].1), "more than 1024 tokens"),
        ("minus", format!("-{}", at[2].1), "more than 1024 tokens"),
        (
            "sqrt",
            format!("{}.sqrt()", at[3].1),
            "more than 1024 tokens",
        ),
        (
            "parens-10000",
            format!("{}q[0]{}", "(".repeat(10_000), ")".repeat(10_000)),
            "nests",
        ),
        (
            "sum-20000",
            format!("q[0]{}", " + q[0]".repeat(19_999)),
            "tokens",
        ),
        (
            "minus-50000",
            format!("{}q[0]", "-".repeat(50_000)),
            "tokens",
        ),
        (
            "sqrt-50000",
            format!("q[0]{}", ".sqrt()".repeat(50_000)),
            "tokens",
        ),
    ];
    for (name, c, says) in &past {
        let file = arm(name, c);
        let out = dir.join(format!("{name}-out"));
        let (rs, csv) = (
            dir.join(format!("{name}.rs")),
            dir.join(format!("{name}.csv")),
        );
        for args in [
            vec!["eval", "--q", "0.3,1.2,-0.7"],
            vec!["codegen", "-o", rs.to_str().unwrap()],
            vec!["analyze", "-q", "--out", out.to_str().unwrap()],
            vec![
                "sweep",
                "-q",
                "--link",
                "2=1:2:2",
                "--out",
                csv.to_str().unwrap(),
            ],
        ] {
            let (rc, _, err) = run(bin().args(&args).arg(&file));
            assert_eq!(rc, 65, "{name} {args:?}: {err}");
            assert!(err.contains(says), "{name} {args:?}: {err}");
            assert!(err.contains(&format!("{name}.toml:1:")), "located: {err}");
            assert!(
                err.len() < 2000,
                "the message quotes the criterion shortened: {err}"
            );
        }
        assert!(
            !out.exists() && !rs.exists() && !csv.exists(),
            "{name}: partial output"
        );
    }
}

#[test]
fn analyze_certify_proves_the_critical_points_or_says_why_not() {
    let dir = scratch("certify");
    let three = dir.join("three.toml");
    std::fs::write(
        &three,
        arm_toml(
            "position",
            &[
                ("revolute", 1.0, 0.0),
                ("revolute", 2.0, 0.0),
                ("revolute", 1.5, 0.0),
            ],
        ),
    )
    .unwrap();
    let (rc, out, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--grid",
            "16",
            "--target",
            "2.5,0.5",
        ])
        .args(["--circle", "0.3,2.6", "--certify=120"])
        .arg(&three)
        .arg("--out")
        .arg(dir.join("three")));
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("its list is proven complete"), "{out}");
    let json = study_json(&dir.join("three"));
    let c = &json["certificate"]["critical"];
    let boxes = c["system"]["boxes"].as_array().unwrap();
    assert_eq!(
        boxes.len(),
        json["critical_points"].as_array().unwrap().len()
    );
    assert_eq!(c["system"]["undecided_boxes"], 0, "{c}");
    assert!(c["system"]["verified"].is_null(), "{c}");
    for (k, b) in boxes.iter().enumerate() {
        assert!(b["index"].is_u64(), "box {k}: {b}");
        assert!(c["found_by_search"][k].is_u64(), "box {k} unmatched: {c}");
    }
    // the algorithmic singular points: all proven outside the band, and the 16 × 16 map
    // misses some that the certificate adds
    let a = &json["certificate"]["algorithmic"];
    assert_eq!(a["system"]["undecided_boxes"], 0, "{a}");
    assert!(a["system"]["verified"].is_null(), "{a}");
    assert!(
        a["system"]["band"].is_string() && a["unexplained"] == serde_json::json!([]),
        "{a}"
    );
    let added = a["found_by_certificate"].as_array().unwrap().len();
    assert!(added > 0, "{a}");
    assert!(
        out.contains("proven free of them")
            && out.contains(&format!(
                "it missed {added}, and {added} of them are now in its list"
            )),
        "{out}"
    );
    // a budget too small for either system: the boxes left are listed, every point the
    // search found lies in a box or in what is left, and the text says nothing is proven
    let (rc, out, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--grid",
            "16",
            "--target",
            "2.5,0.5",
        ])
        .args(["--circle", "0.3,2.6", "--certify=0.001"])
        .arg(&three)
        .arg("--out")
        .arg(dir.join("hurried")));
    assert_eq!(rc, 0, "{err}");
    let json = study_json(&dir.join("hurried"));
    for (system, what) in [
        ("critical", "critical"),
        ("algorithmic", "algorithmic singular"),
    ] {
        let s = &json["certificate"][system];
        assert!(s["system"]["undecided_boxes"].as_u64() > Some(0), "{s}");
        assert!(s["system"]["undecided_volume"].as_f64() > Some(0.0), "{s}");
        assert!(s["unexplained"] == serde_json::json!([]), "{s}");
        let words = format!("left undecided: there may be {what} points the list lacks");
        assert!(out.contains(&words), "{out}");
    }
    assert!(!out.contains("proven complete"), "{out}");
    // without --certify there is no certificate in the record
    let (rc, _, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--grid",
            "16",
            "--target",
            "2.5,0.5",
        ])
        .args(["--circle", "0.3,2.6"])
        .arg(&three)
        .arg("--out")
        .arg(dir.join("plain")));
    assert_eq!(rc, 0, "{err}");
    assert!(study_json(&dir.join("plain")).get("certificate").is_none());

    // a pose task: its critical points certified, its algorithmic set said not to be
    let pose = dir.join("pose.toml");
    let links = [
        ("revolute", 1.0, 0.0),
        ("revolute", 0.8, 0.0),
        ("revolute", 0.7, 0.0),
        ("revolute", 0.5, 0.0),
    ];
    std::fs::write(&pose, arm_toml("pose", &links)).unwrap();
    let (rc, out, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--grid",
            "16",
            "--target",
            "1.5,0.5,0.3",
        ])
        .args(["--line", "1.5,0.5,1.6,0.6", "--certify=60"])
        .arg(&pose)
        .arg("--out")
        .arg(dir.join("pose")));
    assert_eq!(rc, 0, "{err}");
    let json = study_json(&dir.join("pose"));
    let c = &json["certificate"]["critical"];
    assert_eq!(c["system"]["undecided_boxes"], 0, "{c}");
    let boxes = c["system"]["boxes"].as_array().unwrap().len();
    assert!(boxes >= 4, "{c}");
    assert_eq!(boxes, json["critical_points"].as_array().unwrap().len());
    assert!(json["certificate"]["algorithmic"].is_null(), "{json}");
    assert!(
        out.contains("No certificate of the algorithmic singular points"),
        "{out}"
    );
    // a prismatic base is refused with the reason, and so is a time budget that is not one
    let slider = dir.join("slider.toml");
    let joints = [
        ("prismatic", 0.5, 0.0),
        ("revolute", 1.0, 0.0),
        ("revolute", 1.0, 0.0),
        ("revolute", 1.0, 0.0),
    ];
    std::fs::write(&slider, arm_toml("position", &joints)).unwrap();
    let (rc, _, err) = run(bin()
        .args([
            "analyze",
            "-q",
            "--no-animations",
            "--grid",
            "16",
            "--target",
            "1.5,0.5",
        ])
        .arg("--certify")
        .arg(&slider)
        .arg("--out")
        .arg(dir.join("slider")));
    assert_eq!(rc, 1, "{err}");
    assert!(err.contains("needs a revolute first joint"), "{err}");
    // refused before the study runs: no record is written
    assert!(!dir.join("slider").join("study.json").exists());
    for (bad, rc_expected, message) in [
        (
            "--certify=0",
            64,
            "--certify: 0 is not a positive number of seconds",
        ),
        (
            "--certify=-3",
            64,
            "--certify: -3 is not a positive number of seconds",
        ),
        ("--certify=soon", 2, "`soon` is not a number"),
        ("--certify=inf", 2, "`inf` is not finite"),
    ] {
        let (rc, _, err) = run(bin()
            .args(["analyze", bad])
            .arg(&three)
            .arg("--out")
            .arg(dir.join("bad")));
        assert_eq!(rc, rc_expected, "{bad}: {err}");
        assert!(err.contains(message), "{bad}: {err}");
        assert!(!dir.join("bad").exists());
    }
}

/// A URDF goes wherever a TOML goes: codegen writes the solver of the equivalent TOML,
/// analyze runs on a chain with fixed joints and a branch (`--tip`), and the chain and
/// plane are said on standard error; URDF options with a TOML file are refused.
#[test]
fn a_urdf_arm_goes_where_a_toml_arm_goes() {
    let dir = scratch("urdf");
    let urdf = root().join("examples/urdf/three_r.urdf");
    let toml = dir.join("three_r.toml");
    std::fs::write(
        &toml,
        "name = \"ThreeR\"\n[[joint]]\nkind = \"revolute\"\na = 1.0\nlimits = [-2.5, 2.5]\n\
         [[joint]]\nkind = \"revolute\"\na = 0.8\nlimits = [-2.8, 2.8]\n\
         [[joint]]\nkind = \"revolute\"\na = 0.6\n",
    )
    .unwrap();
    let code = |arm: &Path| {
        let (rc, out, err) = run(bin().arg("codegen").arg(arm));
        assert_eq!(rc, 0, "{err}");
        // the header names the file it came from; the code is the same
        out.lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(code(&urdf), code(&toml));

    let offsets = root().join("examples/urdf/four_r_offsets.urdf");
    let out = dir.join("four");
    let (rc, text, err) = run(bin()
        .arg("analyze")
        .arg(&offsets)
        .args([
            "--tip",
            "flange",
            "--target",
            "1.5,0.8",
            "--grid",
            "16",
            "--no-animations",
            "-q",
            "--out",
        ])
        .arg(&out));
    assert_eq!(rc, 0, "{err}");
    assert!(
        err.contains("chain `world` → `flange` (j1, j2, j3, j4)")
            && err.contains("the tip link's angle is φ + 0.500000 rad"),
        "{err}"
    );
    assert!(
        text.contains("global max") && out.join("study.json").exists(),
        "{text}"
    );

    let (rc, _, err) = run(bin().arg("eval").arg(&offsets).args(["--q", "0,0,0,0"]));
    assert_eq!(rc, 65, "{err}");
    // placed on the <robot> element
    let robot = std::fs::read_to_string(&offsets)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("<robot"))
        .unwrap()
        + 1;
    assert!(
        err.contains(&format!(
            ":{robot}:1: 2 leaf links below `world` (flange, camera): name the tip"
        )),
        "{err}"
    );
    let (rc, _, err) = run(bin()
        .arg("eval")
        .arg(&toml)
        .args(["--base", "b", "--q", "0,0,0"]));
    assert_eq!(rc, 64, "{err}");
    assert!(err.contains("--base: applies to URDF files"), "{err}");
}

/// `optimize` on a 4R arm (not the paper's): the optimum as a description that loads and
/// analyses, the trace, the figure; a bad variable or objective is refused by its flag,
/// with exit 64 and nothing written.
#[test]
fn optimize_writes_the_optimum_and_refuses_bad_variables() {
    let dir = scratch("optimize");
    let arm = root().join("examples/four_r.toml");
    let out = dir.join("opt");
    let (rc, stdout, err) = run(bin()
        .args([
            "optimize",
            "-q",
            "--vary",
            "a4=0.3:1.0",
            "--circle",
            "0.3,2.0",
            "--within-reach",
        ])
        .args([
            "--restarts",
            "1",
            "--iterations",
            "4",
            "--figure-grid",
            "3",
            "--no-study",
        ])
        .arg(&arm)
        .arg("--out")
        .arg(&out));
    assert_eq!(rc, 0, "{err}");
    assert!(stdout.starts_with("Optimum after "), "{stdout}");
    let optimum = nullspace_commands::load(&out.join("optimum.toml")).unwrap();
    assert_eq!(optimum.spec.n(), 4);
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    assert!(
        trace.starts_with("restart,evaluation,a4,objective\n0,0,"),
        "{trace}"
    );
    assert!(out.join("objective.png").exists() && out.join("objective.svg").exists());
    for (args, says) in [
        (
            ["--vary", "a9=1:2", "--objective", "two_stage_margin"],
            "--vary: `a9`: the arm has joints 1 to 4",
        ),
        (
            ["--vary", "a2=1:2", "--objective", "margin"],
            "--objective: column 1: `margin` is no objective",
        ),
    ] {
        let bad = dir.join("bad");
        let (rc, _, err) = run(bin()
            .arg("optimize")
            .args(args)
            .arg(&arm)
            .arg("--out")
            .arg(&bad));
        assert_eq!(rc, 64, "{err}");
        assert!(err.contains(says), "{err}");
        assert!(!bad.exists());
    }
}

/// The base's offset θ1 rotates the whole arm, which changes no sign of ZᵀBZ on the
/// θ2–θ3 map: the report says no design is better instead of naming an optimum. An unwritable `--out` is refused
/// before the search.
#[test]
fn optimize_says_when_the_objective_is_flat_and_refuses_an_unwritable_out_first() {
    let dir = scratch("optimize_flat");
    let paper = root().join("examples/paper.toml");
    let (rc, stdout, err) = run(bin()
        .args([
            "optimize",
            "-q",
            "--vary",
            "theta1=-0.5:0.5",
            "--objective",
            "sfs_fraction",
        ])
        .args([
            "--restarts",
            "1",
            "--iterations",
            "3",
            "--figure-grid",
            "0",
            "--no-study",
            "--grid",
            "16",
        ])
        .arg(&paper)
        .arg("--out")
        .arg(dir.join("out")));
    assert_eq!(rc, 0, "{err}");
    assert!(
        stdout.contains("Every design evaluated scored the same"),
        "{stdout}"
    );
    // (were the search first, this call would run 4 × 10 000 iterations before failing)
    let (rc, _, err) = run(bin()
        .args([
            "optimize",
            "-q",
            "--vary",
            "a2=1:3",
            "--iterations",
            "10000",
        ])
        .arg(&paper)
        .args(["--out", "/proc/no/such"]));
    assert_eq!(rc, 73, "{err}");
    assert!(err.contains("cannot write /proc/no/such"), "{err}");
}
