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
    ``algorithmic_singular_points``, ``algorithmic_search``, ``meta`` and, where
    ``analyze(certify=...)`` asked for it, ``certificate`` (``None`` otherwise): its
    ``critical`` and ``algorithmic`` parts, each with ``system.boxes`` (each proven to
    hold one point), ``found_by_search`` and ``found_by_certificate`` (the points the
    search missed, added to the study's lists).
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

    def _repr_html_(self) -> str:
        if self._html is None:
            with tempfile.TemporaryDirectory(prefix="nullspace-") as d:
                names = self.write(d, figures=True, report=False)
                order = ["fig3_sfs", "fig4_trajectories", "fig2_mcl", "manifold", "arms"]
                shown = [n for n in order if n in names][:4]
                images = []
                for n in shown:
                    with open(os.path.join(d, n + ".png"), "rb") as f:
                        data = base64.b64encode(f.read()).decode("ascii")
                    images.append(
                        f'<figure style="display:inline-block;margin:4px"><img style="max-width:420px" '
                        f'src="data:image/png;base64,{data}"><figcaption>{html.escape(n)}</figcaption></figure>'
                    )
            self._html = (
                f"<div><pre style='font-size:11px'>{html.escape(self.tables())}</pre>{''.join(images)}</div>"
            )
        return self._html
