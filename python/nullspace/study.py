"""A study: the analysis ``nullspace analyze`` runs, with the fields of ``study.json``."""

from __future__ import annotations

import base64
import html
import json
import os
import tempfile
from types import SimpleNamespace
from typing import Any, Optional

import numpy as np

from .errors import ArgumentError

__all__ = ["Study", "Record"]

# Lists of numbers under these keys are configurations: numpy arrays.
_ARRAYS = {"theta", "theta_end", "curvature_eigenvalues", "target"}


class Record(SimpleNamespace):
    """One entry of a study (a critical point, a component, a run...): its fields as
    attributes, configurations as numpy arrays."""


def _record(value: Any, key: Optional[str] = None) -> Any:
    if isinstance(value, dict):
        return Record(**{k: _record(v, k) for k, v in value.items()})
    if isinstance(value, list):
        if key in _ARRAYS and all(isinstance(x, (int, float)) for x in value):
            return np.array(value, dtype=np.float64)
        return [_record(v) for v in value]
    return value


def _restore(arm: Any, call: dict, summary: str, tables: str) -> "Study":
    study = Study.__new__(Study)
    study._set(None, arm, call, summary, tables)
    return study


class Study:
    """One analysis of one arm.

    Its attributes mirror ``study.json``: ``arm`` (n, m, r), ``critical_points`` (each
    with ``theta``, ``h``, ``kind``, ``index``, ``component``...), ``components`` (with
    their Morse checks), ``tracking`` (runs with their outcomes), ``sfs_fraction``,
    ``algorithmic_singular_points``, ``algorithmic_search``, ``algorithmic_curves`` (for a
    pose task the curves those points sample, each traced whole: ``closed``, ``length``,
    ``radius``, ``first_sample``, ``samples``...; empty for a position task), ``meta`` and, where
    ``analyze(certify=...)`` asked for it, ``certificate`` (``None`` otherwise): its
    ``critical`` and ``algorithmic`` parts, each with ``system.boxes`` (each proven to
    hold one point), ``found_by_search`` and ``found_by_certificate`` (the points the
    search missed, added to the study's lists). ``partial`` is ``None`` for a whole study;
    after ``analyze(time_limit=...)`` cut it short, its ``time_limit`` and ``not_done``
    (what was skipped, in words).
    :meth:`to_dict` is ``study.json`` itself.
    """

    def __init__(self, native: Any, arm: Any, call: Optional[dict] = None):
        self._set(native, arm, call or {}, native.summary_json(), native.tables())

    def _set(self, native: Any, arm: Any, call: dict, summary: str, tables: str) -> None:
        self._native = native
        self.arm_model = arm
        # the keywords of the `Arm.analyze` call, to run it again after unpickling
        self._call = call
        self._json = summary
        self._tables = tables
        self._dict = json.loads(summary)
        self.certificate: Any = None
        for k, v in self._dict.items():
            setattr(self, k, _record(v, k))
        self._html: Optional[str] = None

    def __reduce__(self) -> tuple:
        # the arm, the call and the results; not the native study (its figures are
        # drawn from it), which `write` makes again by running the call
        return (_restore, (self.arm_model, self._call, self._json, self._tables))

    def __eq__(self, other: object) -> bool:
        """Studies are equal when their arms and their ``study.json`` are."""
        return isinstance(other, Study) and (self.arm_model, self._json) == (other.arm_model, other._json)

    __hash__ = None  # type: ignore[assignment]

    def to_dict(self) -> dict:
        """``study.json`` as a dict (what the CLI writes for the same arm and options)."""
        return json.loads(self._json)

    def tables(self) -> str:
        """The tables, as ``nullspace analyze`` prints them."""
        return self._tables

    def __str__(self) -> str:
        return self.tables()

    def __repr__(self) -> str:
        a = self._dict["arm"]
        return (
            f"<Study of a {a['n']}-joint arm: {len(self._dict['critical_points'])} critical points, "
            f"{len(self._dict['tracking'])} runs>"
        )

    def write(
        self,
        out_dir: "str | os.PathLike",
        figures: bool = True,
        report: bool = True,
        animations: Optional[int] = None,
    ) -> list:
        """Writes ``study.json`` and, as asked, the figures (PNG and SVG), ``report.html``
        and the runs' animations (GIF, ``animations`` frames each) to ``out_dir``, as the
        CLI does; returns the figures' names. A study that was unpickled runs its
        analysis again first (the figures are drawn from what the analysis keeps; the
        results are the same, the timings in ``meta`` are the new run's)."""
        if self._native is None:
            self._native = self.arm_model.analyze(**self._call)._native
        return self._native.write(os.fspath(out_dir), figures, report, animations)

    def _columns(self, table: str) -> "list[tuple[str, str, list]]":
        """The columns of ``table`` as (name, type, values), type one of int, int? (with
        missing values: a degenerate point has no Morse index), float, str, bool (None
        where a value is missing)."""
        n = self._dict["arm"]["n"]
        if table == "critical_points":
            rows = self._dict["critical_points"]
            r = self._dict["arm"]["r"]
            cols = [("point", "int", list(range(len(rows))))]
            cols += [(f"theta_{k + 1}", "float", [p["theta"][k] for p in rows]) for k in range(n)]
            # the largest principal curvature: what classifies a maximum (every r)
            top = [max(p["curvature_eigenvalues"]) if p["curvature_eigenvalues"] else None for p in rows]
            cols += [("h", "float", [p["h"] for p in rows]), ("max_kappa", "float", top)]
            cols += [
                (f"kappa_{k + 1}", "float", [p["curvature_eigenvalues"][k] if k < len(p["curvature_eigenvalues"]) else None for p in rows])
                for k in range(r)
            ]
            cols += [
                ("kind", "str", [p["kind"] for p in rows]),
                ("index", "int?", [p["index"] for p in rows]),
                ("component", "int", [p["component"] for p in rows]),
                ("global_max", "bool", [p["global_max"] for p in rows]),
            ]
            return cols
        if table == "runs":
            rows = self._dict["tracking"]
            cols = [
                ("start", "int", [t["start"] for t in rows]),
                ("method", "str", [t["method"] for t in rows]),
                ("outcome", "str", [t["outcome"] for t in rows]),
                ("t_end", "float", [t["t_end"] for t in rows]),
                ("closed", "bool", [t["closed"] for t in rows]),
            ]
            cols += [(f"theta_end_{k + 1}", "float", [t["theta_end"][k] for t in rows]) for k in range(n)]
            return cols
        if table == "algorithmic_curves":
            rows = self._dict["algorithmic_curves"]
            wrist = [c.get("wrist_radius") for c in rows]
            return [
                ("curve", "int", list(range(len(rows)))),
                ("closed", "bool", [c["closed"] for c in rows]),
                ("length", "float", [c["length"] for c in rows]),
                ("radius_min", "float", [c["radius"][0] for c in rows]),
                ("radius_max", "float", [c["radius"][1] for c in rows]),
                ("wrist_radius_min", "float", [w[0] if w else None for w in wrist]),
                ("wrist_radius_max", "float", [w[1] if w else None for w in wrist]),
                ("singular_crossings", "int", [c["singular_crossings"] for c in rows]),
                # an open curve's two ends, the end of least |x| first; none for a closed one
                ("ends", "str", [" / ".join(c["ends"]) if c["ends"] else None for c in rows]),
                ("first_sample", "int", [c["first_sample"] for c in rows]),
                ("samples", "int", [c["samples"] for c in rows]),
            ]
        raise ArgumentError(f'table: `{table}`: give "critical_points", "runs" or "algorithmic_curves"')

    def to_pandas(self, table: str = "critical_points") -> Any:
        """The critical points (``table="critical_points"``: one row per point, θ per joint,
        H, the largest principal curvature and each one, kind, Morse index, component), the
        tracking runs (``"runs"``: start, method, outcome, t_end, closed, θ at the end) or,
        for a pose task, the algorithmic singular curves (``"algorithmic_curves"``: closed,
        length, range of |x| and of the wrist radius, kinematic singularities passed
        through, the ends of an open one, its samples' rows in
        ``algorithmic_singular_points``) as a pandas DataFrame with typed columns: int64 (Int64, nullable, for the Morse
        index, which a degenerate point lacks), float64, category for the words, boolean
        (nullable) for the flags. pandas is imported only here (``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError(f"to_pandas needs pandas: pip install pandas ({e})") from None
        dtypes = {"int": "int64", "int?": "Int64", "float": "float64", "str": "category", "bool": "boolean"}
        return pd.DataFrame({name: pd.Series(values, dtype=dtypes[kind]) for name, kind, values in self._columns(table)})

    def to_polars(self, table: str = "critical_points") -> Any:
        """:meth:`to_pandas` as a polars DataFrame: Int64, Float64, Categorical, Boolean.
        polars is imported only here (``pip install polars``)."""
        try:
            import polars as pl
        except ImportError as e:
            raise ImportError(f"to_polars needs polars: pip install polars ({e})") from None
        dtypes = {"int": pl.Int64, "int?": pl.Int64, "float": pl.Float64, "str": pl.Categorical, "bool": pl.Boolean}
        return pl.DataFrame([pl.Series(name, values, dtype=dtypes[kind]) for name, kind, values in self._columns(table)])

    def _repr_html_(self) -> str:
        """For notebooks: the tables as HTML and two figures, the SFS map (PNG) and the task
        space (SVG), a few hundred kB; ``write`` is for the whole report."""
        if self._html is None:
            d = self._dict
            a = d["arm"]
            cell = lambda v: html.escape(f"{v:.5g}" if isinstance(v, float) else "–" if v is None else str(v))

            def table(caption: str, headers: list, rows: list) -> str:
                head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
                body = "".join("<tr>" + "".join(f"<td>{cell(c)}</td>" for c in r) + "</tr>" for r in rows)
                return (
                    f"<table style='font-size:12px'><caption style='text-align:left'><b>{html.escape(caption)}</b></caption>"
                    f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
                )

            points = table(
                f"{len(d['critical_points'])} critical points of H",
                ["#", "θ", "H", "max κ", "kind", "index", "component", ""],
                [
                    [k, ", ".join(f"{t:.4f}" for t in p["theta"]), p["h"], max(p["curvature_eigenvalues"], default=None), p["kind"], p["index"], p["component"], "global max" if p["global_max"] else ""]
                    for k, p in enumerate(d["critical_points"])
                ],
            )
            checks = table(
                "components",
                ["#", "dimension", "Betti numbers", "by Morse index", "check"],
                [[k, c["dimension"], c.get("betti"), c.get("index_counts"), c["check"]] for k, c in enumerate(d["components"])],
            )
            runs = table(
                "tracking runs",
                ["start", "method", "outcome", "t_end", "closed"],
                [[t["start"], t["method"].replace("_", " "), t["outcome"].replace("_", " "), t["t_end"], t["closed"]] for t in d["tracking"]],
            )
            # (no SFS fraction without a revolute base, or where a time limit skipped it)
            sfs = "not computed" if d["sfs_fraction"] is None else f"{d['sfs_fraction']:.4f}"
            partial = d.get("partial")
            head = (
                f"<p>A {a['n']}-joint arm (m = {a['m']}, r = {a['r']}): SFS fraction {sfs}, "
                # a pose task's points are samples of its curves: count the curves
                + (
                    f"{len(d['algorithmic_curves'])} algorithmic singular curves"
                    if d["algorithmic_curves"]
                    else f"{len(d['algorithmic_singular_points'])} algorithmic singular points"
                )
                + ("; certified (see <code>study.certificate</code>)" if d.get("certificate") else "")
                + "</p>"
                + (
                    f"<p><strong>Partial:</strong> the time limit of {partial['time_limit']} s was reached; "
                    f"not done: {html.escape('; '.join(partial['not_done']))}.</p>"
                    if partial
                    else ""
                )
            )
            figures = []
            with tempfile.TemporaryDirectory(prefix="nullspace-") as tmp:
                names = self.write(tmp, figures=True, report=False)
                for stem, ext, mime in [("fig3_sfs", "png", "image/png"), ("task_space", "svg", "image/svg+xml")]:
                    if stem in names:
                        with open(os.path.join(tmp, f"{stem}.{ext}"), "rb") as f:
                            data = base64.b64encode(f.read()).decode("ascii")
                        figures.append(
                            f'<figure style="display:inline-block;margin:4px"><img style="max-width:420px" '
                            f'src="data:{mime};base64,{data}"><figcaption>{html.escape(stem)}</figcaption></figure>'
                        )
            self._html = f"<div>{head}{points}{checks}{runs}{''.join(figures)}</div>"
        return self._html
