"""The README's Python example and python/examples/paper.py run as written."""

import contextlib
import io
import os
import re
import runpy
import sys

from conftest import ROOT


def test_the_readme_example_runs(tmp_path, monkeypatch):
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert "(1000, 2, 3) (1000, 3, 1)" in out.getvalue()
    assert "12 critical points" in out.getvalue()
    assert (tmp_path / "out/python/study.json").exists()


def test_the_paper_example_prints_section_iv(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["paper.py", str(tmp_path / "paper")])
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        runpy.run_path(str(ROOT / "python/examples/paper.py"), run_name="__main__")
    text = out.getvalue()
    assert "12 critical points, 6 maxima" in text and "global max" in text
    assert sorted(os.listdir(tmp_path / "paper"))[:3] == ["arms.png", "arms.svg", "fig2_mcl.png"]
