"""The answer of :meth:`Arm.optimize`: the best design, its objective and the trace."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple

if TYPE_CHECKING:
    from .arm import Arm

__all__ = ["Optimum"]


@dataclass(frozen=True)
class Optimum:
    """The best design :meth:`Arm.optimize` found.

    ``arm`` is the optimal :class:`Arm`; ``values`` the design variables there (by name);
    ``objective`` the objective's value; ``terms`` each objective's own value
    (``two_stage_margin``, ``invertible_range``, ``sfs_fraction``, ``start_h``; ``None`` where the
    objective does not read it); ``trace`` every design evaluated, as
    ``(restart, evaluation, values, objective)`` in the order of the runs.
    """

    arm: "Arm"
    values: Dict[str, float]
    objective: float
    terms: Dict[str, Optional[float]]
    trace: List[Tuple[int, int, Tuple[float, ...], float]]

    def to_pandas(self) -> Any:
        """The trace as a pandas DataFrame: ``restart``, ``evaluation``, one column per
        variable, ``objective``."""
        import pandas as pd

        names = list(self.values)
        rows = [
            {"restart": r, "evaluation": e, **dict(zip(names, x)), "objective": o}
            for r, e, x, o in self.trace
        ]
        return pd.DataFrame(rows, columns=["restart", "evaluation", *names, "objective"])
