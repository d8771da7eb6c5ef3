"""The native half of nullspace (Rust, pyo3): use the ``nullspace`` package instead."""

from typing import Callable, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

MAX_JOINTS: int
__version__: str

class Arm:
    def __init__(self, text: str, file: str) -> None: ...
    @staticmethod
    def from_urdf(
        text: str, file: str, base: Optional[str] = None, tip: Optional[str] = None, task: Optional[str] = None
    ) -> Tuple["Arm", dict]: ...
    @staticmethod
    def from_parts(
        name: str,
        task: str,
        criterion: Optional[str],
        joints: list[tuple[str, Union[float, str], Union[float, str], Optional[list[float]]]],
        parameters: list[tuple[str, float]],
    ) -> "Arm": ...
    @property
    def name(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def criterion(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def m(self) -> int: ...
    @property
    def joints(self) -> List[Tuple[str, Union[float, str], Union[float, str], Optional[Tuple[float, float]]]]: ...
    @property
    def parameters(self) -> List[Tuple[str, Optional[float]]]: ...
    def to_toml(self) -> str: ...
    def codegen(self) -> str: ...
    def check_rows(self, rows: int, with_qd: bool, quantities: Optional[Sequence[str]] = None) -> None: ...
    def evaluate(
        self,
        q: npt.NDArray[np.float64],
        qd: Optional[npt.NDArray[np.float64]] = None,
        quantities: Optional[Sequence[str]] = None,
    ) -> Tuple[List[Tuple[str, List[int]]], npt.NDArray[np.float64], List[Optional[str]]]: ...
    def analyze(
        self,
        provenance: str,
        target: Optional[Sequence[float]] = None,
        circle: Optional[Tuple[float, float]] = None,
        line: Optional[Sequence[float]] = None,
        grid: Optional[int] = None,
        slice: Optional[Sequence[int]] = None,
        starts: Optional[str] = None,
        basis: Optional[str] = None,
        certify: bool = False,
        seconds: Optional[float] = None,
        time_limit: Optional[float] = None,
        progress: Optional[Callable[[str, int, int], None]] = None,
    ) -> Study: ...
    def optimize(
        self,
        vary: List[Tuple[str, float, float]],
        objective: Optional[str] = None,
        circle: Optional[Tuple[float, float]] = None,
        line: Optional[Sequence[float]] = None,
        phi: Optional[float] = None,
        max_total_length: Optional[float] = None,
        within_reach: bool = False,
        restarts: Optional[int] = None,
        iterations: Optional[int] = None,
        seed: Optional[int] = None,
        grid: Optional[int] = None,
        method: Optional[str] = None,
    ) -> Tuple["Arm", List[float], float, List[Tuple[str, Optional[float]]], List[Tuple[int, int, List[float], float]]]: ...
    def with_lengths(self, lengths: List[Tuple[int, float]]) -> "Arm": ...
    def design(
        self, circle: Optional[Tuple[float, float]] = None, phi: Optional[float] = None, grid: Optional[int] = None
    ) -> tuple: ...

class Study:
    def summary_json(self) -> str: ...
    def tables(self) -> str: ...
    def write(
        self, out: str, figures: bool = True, report: bool = True, animations: Optional[int] = None
    ) -> List[str]: ...
