"""The study from Python is the CLI's: the same study.json, the same files."""

import collections
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import nullspace
from conftest import EXAMPLES, ROOT, cli, peer, require_peers


@pytest.fixture(scope="module")
def paper_study():
    arm = nullspace.Arm.from_toml(EXAMPLES / "paper.toml")
    return arm.analyze(target=(2, 0), circle=(1, 3), grid=64)


def test_the_paper_has_twelve_critical_points(paper_study):
    s = paper_study
    assert len(s.critical_points) == 12
    kinds = sorted(p.kind for p in s.critical_points)
    # a circle: as many maxima as minima (Morse: χ = 0), two of them the global maximum
    assert kinds.count("maximum") == 6 and kinds.count("minimum") == 6
    assert sum(p.global_max for p in s.critical_points) == 2
    assert all(isinstance(p.theta, np.ndarray) and p.theta.shape == (3,) for p in s.critical_points)
    assert s.components[0].check == "consistent with the topology"
    assert 0.0 < s.sfs_fraction < 1.0
    # Section IV: the gradient projection closes the circle from all twelve starts; the
    # extended Jacobian from four, and meets algorithmic singularities from four and
    # kinematic ones from four; from both global maxima it closes the circle
    outcomes = collections.Counter((r.method, r.outcome) for r in s.tracking)
    assert outcomes == {
        ("gradient_projection", "completed"): 12,
        ("extended_jacobian", "completed"): 4,
        ("extended_jacobian", "algorithmic_singularity"): 4,
        ("extended_jacobian", "kinematic_singularity"): 4,
    }, outcomes
    best = {k for k, p in enumerate(s.critical_points) if p.global_max}
    assert all(r.outcome == "completed" for r in s.tracking if r.start in best)


def run_cli(args, out):
    subprocess.run([cli(), "analyze", *args, "--out", str(out), "--quiet", "--no-animations"], check=True, capture_output=True)
    return json.loads((out / "study.json").read_text())


@pytest.mark.parametrize(
    "file, keywords, args",
    [
        ("paper.toml", dict(target=(2, 0), circle=(1, 3), grid=64), ["--target", "2,0", "--circle", "1,3", "--grid", "64"]),
        ("four_r.toml", dict(circle=(0.3, 2.0), grid=32), ["--circle", "0.3,2.0", "--grid", "32"]),
        ("paper_joint_limits.toml", dict(line=(2.0, 0.0, 2.5, 1.0), grid=32, basis="adjugate"), ["--line=2,0,2.5,1", "--grid", "32", "--basis", "adjugate"]),
        # r = 3: both take the one default of the starts (the maxima), neither saying so
        ("five_r.toml", dict(circle=(0.5, 2.6), grid=16), ["--circle", "0.5,2.6", "--grid", "16"]),
    ],
)
def test_to_dict_is_the_clis_study_json(tmp_path, file, keywords, args):
    arm = nullspace.Arm.from_toml(EXAMPLES / file)
    study = arm.analyze(**keywords)
    expected = run_cli([str(EXAMPLES / file), *args], tmp_path / "cli")
    assert study.to_dict() == expected
    study.write(tmp_path / "py", animations=None)
    assert json.loads((tmp_path / "py" / "study.json").read_text()) == expected
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))


def test_the_report_quotes_the_call_it_came_from(tmp_path):
    arm = nullspace.Arm.from_toml(EXAMPLES / "paper.toml")
    arm.analyze(target=(2, 0), grid=16).write(tmp_path, animations=None)
    page = (tmp_path / "report.html").read_text()
    assert "Arm.analyze(target=(2.0, 0.0), grid=16)" in page
    assert "nullspace analyze" not in page


def test_write_writes_what_is_asked(tmp_path, paper_study):
    only = tmp_path / "json"
    assert paper_study.write(only, figures=False, report=False) == []
    assert os.listdir(only) == ["study.json"]
    with pytest.raises(nullspace.ArgumentError, match="figures"):
        paper_study.write(tmp_path / "x", figures=False, report=True)
    full = tmp_path / "full"
    names = paper_study.write(full, animations=3)
    assert "fig3_sfs" in names and (full / "report.html").stat().st_size > 0
    assert any(f.endswith(".gif") for f in os.listdir(full))


def test_an_unwritable_directory_is_an_os_error(tmp_path, paper_study):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(nullspace.OutputError) as e:
        paper_study.write(blocker / "out")
    assert isinstance(e.value, OSError)


def test_the_notebook_view_is_html_tables_and_two_figures():
    # at the default grid, as a notebook user runs it: a few hundred kB, not megabytes
    study = nullspace.Arm.from_toml(EXAMPLES / "paper.toml").analyze(target=(2, 0), circle=(1, 3))
    page = study._repr_html_()
    assert len(page.encode()) < 400_000, len(page.encode())
    assert "<pre" not in page and page.count("<table") == 3
    assert page.count("<tr>") == 1 + 12 + 1 + 1 + 1 + len(study.tracking)  # header rows + rows
    assert "12 critical points of H" in page and "global max" in page and "consistent with the topology" in page
    assert page.count("<img") == 2 and "data:image/png;base64," in page and "data:image/svg+xml;base64," in page
    assert "global max" in str(study)


def test_frames_have_named_typed_columns(paper_study):
    pd = peer("pandas")
    pl = peer("polars")
    points = paper_study.to_pandas()
    assert list(points.columns) == ["point", "theta_1", "theta_2", "theta_3", "h", "max_kappa", "kappa_1", "kind", "index", "component", "global_max"]
    assert len(points) == 12 and points["kind"].dtype == "category" and points["global_max"].dtype == "boolean"
    assert str(points["h"].dtype) == "float64" and str(points["index"].dtype) == "Int64"
    assert points.loc[points["global_max"], "h"].tolist() == [p.h for p in paper_study.critical_points if p.global_max]
    np.testing.assert_array_equal(points[["theta_1", "theta_2", "theta_3"]].to_numpy(), np.array([p.theta for p in paper_study.critical_points]))
    runs = paper_study.to_pandas("runs")
    assert list(runs.columns)[:5] == ["start", "method", "outcome", "t_end", "closed"] and len(runs) == len(paper_study.tracking)
    assert runs["outcome"].tolist() == [t.outcome for t in paper_study.tracking] and runs["outcome"].dtype == "category"
    # undecided (a run that did not complete) is a missing value, not False
    assert [None if v is pd.NA else v for v in runs["closed"].tolist()] == [t.closed for t in paper_study.tracking]
    assert runs["closed"].isna().sum() == sum(t.closed is None for t in paper_study.tracking) > 0
    frame = paper_study.to_polars()
    assert frame.schema["kind"] == pl.Categorical and frame.schema["index"] == pl.Int64 and frame.schema["global_max"] == pl.Boolean
    assert frame["h"].to_list() == points["h"].tolist()
    assert paper_study.to_polars("runs").height == len(runs)
    with pytest.raises(nullspace.ArgumentError, match="critical_points"):
        paper_study.to_pandas("points")


def test_frames_and_the_notebook_view_of_an_arm_with_r_2():
    # not the paper's: four joints, a surface of critical points with several curvatures each
    peer("pandas")
    arm = nullspace.Arm(joints=[nullspace.revolute(a) for a in (1.1, 0.9, 0.7, 0.5)])
    study = arm.analyze(target=(1.5, 0.8), circle=(0.2, 1.6), grid=16)
    points = study.to_pandas()
    assert [c for c in points.columns if c.startswith("kappa_")] == ["kappa_1", "kappa_2"]
    np.testing.assert_array_equal(points["max_kappa"], [max(p.curvature_eigenvalues) for p in study.critical_points])
    assert (points.loc[points["kind"] == "maximum", "max_kappa"] < 0).all()
    page = study._repr_html_()
    assert page.count("<tr>") == 1 + len(points) + 1 + len(study.components) + 1 + len(study.tracking)


@pytest.mark.parametrize(
    "keywords, error, match",
    [
        (dict(target=(2, 0, 1)), nullspace.ArgumentError, "^target: 3 coordinates, but a position task has 2"),
        (dict(circle=(-1, 3)), nullspace.ArgumentError, "radius"),
        (dict(circle=(1, 3), line=(0, 0, 1, 1)), nullspace.ArgumentError, "not both"),
        (dict(grid=4), nullspace.ArgumentError, r"^grid: 4 is not in 8\.\.=4096$"),
        (dict(slice=(2, 3)), nullspace.ArgumentError, "^slice: 2,3: a 3-joint arm's map is the whole"),
        (dict(starts="some"), nullspace.ArgumentError, "^starts: `some`"),
        (dict(basis="qr"), nullspace.ArgumentError, "^basis: `qr`"),
        (dict(target=("a", 0)), nullspace.ArgumentError, "numbers"),
        (dict(target=(50, 0)), nullspace.AnalysisError, "not reachable"),
    ],
)
def test_bad_options_raise(keywords, error, match):
    arm = nullspace.Arm.from_toml(EXAMPLES / "paper.toml")
    with pytest.raises(error, match=match):
        arm.analyze(**{"grid": 16, **keywords})


def test_certify_proves_the_critical_points_of_an_arm_that_is_not_the_papers():
    arm = nullspace.Arm(joints=[nullspace.revolute(1.0), nullspace.revolute(2.0), nullspace.revolute(1.5)])
    s = arm.analyze(target=(2.5, 0.5), circle=(0.3, 2.6), grid=16, certify=True)
    c = s.certificate.critical
    assert len(c.system.boxes) == len(s.critical_points) > 0
    assert c.system.undecided_boxes == 0 and c.system.verified is None
    assert all(b.index is not None for b in c.system.boxes)
    assert sorted(c.found_by_search) == list(range(len(s.critical_points)))
    assert "its list is proven complete" in s.tables()
    # on the coarse grid the search finds half of the algorithmic singular points: every
    # one it found is in a certified box, and the ones it missed join the study's list
    a = s.certificate.algorithmic
    assert a.system.undecided_boxes == 0 and a.system.band and a.unexplained == []
    found = [f for f in a.found_by_search if f is not None]
    missed = len(a.system.boxes) - len(found)
    listed = len(s.algorithmic_singular_points)
    assert missed > 0 and listed == len(a.system.boxes)
    assert sorted(found) == list(range(listed - missed))
    assert a.found_by_certificate == list(range(listed - missed, listed))
    assert f"it missed {missed}, and {missed} of them are now in its list" in s.tables()
    assert arm.analyze(target=(2.5, 0.5), circle=(0.3, 2.6), grid=16).certificate is None


@pytest.mark.parametrize("bad", ["soon", 0, -1.0, [60]])
def test_certify_refuses_what_is_not_a_budget(bad):
    arm = nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3)
    with pytest.raises(nullspace.ArgumentError):
        arm.analyze(target=(1.5, 0.5), grid=16, certify=bad)


def test_certify_proves_a_pose_tasks_critical_points_and_says_why_not_its_algorithmic_set():
    arm = nullspace.Arm(task="pose", joints=[nullspace.revolute(a) for a in (1.0, 0.8, 0.7, 0.5)])
    study = arm.analyze(target=(1.5, 0.5, 0.3), line=(1.5, 0.5, 1.6, 0.6), grid=16, certify=60)
    c = study.to_dict()["certificate"]
    assert c["critical"]["system"]["undecided_boxes"] == 0
    assert len(c["critical"]["system"]["boxes"]) == len(study.critical_points) >= 4
    assert c["algorithmic"] is None


def test_certify_says_why_a_prismatic_base_is_not_certified():
    arm = nullspace.Arm(joints=[nullspace.prismatic(0.5)] + [nullspace.revolute(1.0)] * 3)
    with pytest.raises(nullspace.AnalysisError, match="needs a revolute first joint"):
        arm.analyze(target=(1.5, 0.5), grid=16, certify=True)

def test_a_pose_tasks_algorithmic_curves_are_a_table():
    # the manipulability of a pose task does not change with the last joint: every curve
    # is that joint's circle, of length 2π, through a fixed wrist
    peer("pandas")
    arm = nullspace.Arm(task="pose", joints=[nullspace.revolute(a) for a in (1.0, 0.8, 0.7, 0.5)])
    study = arm.analyze(target=(1.5, 0.5, 0.3), line=(1.5, 0.5, 1.6, 0.6), grid=16)
    curves = study.to_pandas("algorithmic_curves")
    assert len(curves) == len(study.algorithmic_curves) >= 4
    assert curves["closed"].all() and (curves["length"] - 2 * np.pi).abs().max() < 1e-6
    assert (curves["wrist_radius_max"] - curves["wrist_radius_min"]).max() < 1e-9
    assert curves["ends"].isna().all()
    assert int(curves["samples"].sum()) == len(study.algorithmic_singular_points)
    assert list(curves["first_sample"]) == list(np.cumsum([0] + list(curves["samples"]))[:-1])
    # the notebook view counts curves, not their samples
    assert f"{len(curves)} algorithmic singular curves" in study._repr_html_()
    # a position task has none
    three = nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3)
    assert len(three.analyze(target=(1.5, 0.5), grid=16).to_pandas("algorithmic_curves")) == 0
