"""Design sweeps: the CLI's ``nullspace sweep``, one design per task, on this machine's
threads or on a Dask cluster."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

from .arm import Arm
from .errors import ArgumentError

__all__ = ["sweep", "design_grid"]

#: The columns after ``design`` and ``a1`` … ``an``, as the CLI's CSV names them.
COLUMNS = ["sfs_fraction", "sfs_half_width", "two_stage_start_h", "two_stage_outcome", "two_stage_t_end", "closed", "error"]


def design_grid(arm: Arm, links: Mapping[int, Sequence[float]]) -> list:
    """The grid of designs ``sweep --link`` runs: every combination of the lengths given
    per link (1-based), the first link's varying slowest, the other links as in ``arm``."""
    keys = list(links)
    out = []
    for values in itertools.product(*(list(links[k]) for k in keys)):
        native = arm._native.with_lengths([(int(k), float(v)) for k, v in zip(keys, values)])
        out.append(Arm._of(native))
    return out


def _row(arm: Arm, circle: Optional[Tuple[float, float]], phi: Optional[float], grid: Optional[int]) -> tuple:
    # one task: runs where the arm is (a thread here, a worker process on a cluster)
    return arm._native.design(circle, phi, grid)


def sweep(
    arm: Arm,
    designs: Union[Mapping[int, Sequence[float]], Sequence[Arm]],
    circle: Optional[Tuple[float, float]] = None,
    phi: Optional[float] = None,
    grid: Optional[int] = None,
    client: Any = None,
) -> Any:
    """Per design, the SFS fraction and the two-stage method's run along the circle, as a
    pandas DataFrame with the CLI's CSV columns (``design``, ``a1`` … ``an``,
    ``sfs_fraction``, ``sfs_half_width``, ``two_stage_start_h``, ``two_stage_outcome``,
    ``two_stage_t_end``, ``closed``, ``error``). ``designs`` is a grid (``{link: lengths}``,
    as ``--link``) or a list of arms. Each design is one task: on this machine's threads by
    default, on a Dask ``distributed.Client`` when ``client`` is given (arms pickle; every
    worker needs nullspace installed). ``circle``, ``phi`` and ``grid`` default to the CLI's.
    """
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(f"sweep returns a pandas DataFrame: pip install pandas ({e})") from None
    arms = design_grid(arm, designs) if isinstance(designs, Mapping) else list(designs)
    if not arms or not all(isinstance(a, Arm) for a in arms):
        raise ArgumentError("designs: give {link: lengths} or a non-empty list of arms")
    circle = None if circle is None else (float(circle[0]), float(circle[1]))
    if client is None:
        with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            rows = list(pool.map(lambda a: _row(a, circle, phi, grid), arms))
    else:
        futures = client.map(_row, arms, circle=circle, phi=phi, grid=grid, pure=False)
        rows = client.gather(futures)
    n = max(len(r[0]) for r in rows)
    data: dict = {"design": pd.Series(range(len(rows)), dtype="int64")}
    for k in range(n):
        data[f"a{k + 1}"] = pd.Series([r[0][k] for r in rows], dtype="float64")
    kinds = ["float64", "float64", "float64", "category", "float64", "boolean", "string"]
    for j, (name, kind) in enumerate(zip(COLUMNS, kinds)):
        data[name] = pd.Series([r[j + 1] for r in rows], dtype=kind)
    return pd.DataFrame(data)
