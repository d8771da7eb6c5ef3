"""Arms: described by keywords, TOML or a Robotics Toolbox model; evaluated with numpy."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from .errors import ArgumentError
from .study import Study

if TYPE_CHECKING:
    from .optimize import Optimum

__all__ = ["Joint", "revolute", "prismatic", "Arm", "Evaluation", "MAX_JOINTS"]

#: The most joints :meth:`Arm.evaluate` and :meth:`Arm.analyze` take (the interpreter's
#: limit, ``nullspace_interp::MAX_INTERPRETED_JOINTS`` in Rust; the derive takes 16).
MAX_JOINTS: int = _native.MAX_JOINTS

Number = Union[float, str]


@dataclass(frozen=True)
class Joint:
    """One planar Denavit–Hartenberg joint and the link after it.

    ``kind`` is ``"revolute"`` (the joint variable adds to the link's angle, ``theta`` is
    a constant offset) or ``"prismatic"`` (the variable adds to the link's length ``a``,
    ``theta`` is its fixed angle). ``a`` and ``theta`` are numbers or the names of
    parameters; ``limits`` is ``(lower, upper)`` or ``None``.

    >>> revolute(3.0)
    Joint(kind='revolute', a=3.0, theta=0.0, limits=None)
    """

    kind: str
    a: Number
    theta: Number = 0.0
    limits: Optional[Tuple[float, float]] = None


def revolute(a: Number, theta: Number = 0.0, limits: Optional[Tuple[float, float]] = None) -> Joint:
    """A revolute joint with link length ``a``.

    >>> revolute("l2", limits=(-2.0, 2.0)).limits
    (-2.0, 2.0)
    """
    return Joint("revolute", a, theta, None if limits is None else (float(limits[0]), float(limits[1])))


def prismatic(a: Number, theta: Number = 0.0, limits: Optional[Tuple[float, float]] = None) -> Joint:
    """A prismatic joint: length ``a`` plus the joint variable, at fixed angle ``theta``.

    >>> prismatic(0.5, theta=0.3).kind
    'prismatic'
    """
    return Joint("prismatic", a, theta, None if limits is None else (float(limits[0]), float(limits[1])))


def _number(x: Any, what: str) -> Union[float, str]:
    # a parameter's name, or anything float() takes; the rest (finite, a Rust
    # identifier) is the description's rule, checked once in Rust
    if isinstance(x, str):
        return x
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ArgumentError(f"{what} must be a number or a parameter's name, not {x!r}") from None


def _joint_parts(joints: Sequence[Joint]) -> list:
    parts = []
    for k, j in enumerate(joints):
        if not isinstance(j, Joint):
            raise ArgumentError(f"joints[{k}] is {j!r}: give nullspace.revolute(...) or nullspace.prismatic(...)")
        limits = None if j.limits is None else [_number(v, f"joints[{k}].limits") for v in j.limits]
        if limits is not None and any(isinstance(v, str) for v in limits):
            raise ArgumentError(f"joints[{k}].limits must be numbers, not {j.limits!r}")
        parts.append((str(j.kind), _number(j.a, f"joints[{k}].a"), _number(j.theta, f"joints[{k}].theta"), limits))
    return parts


def _text_of(source: Any, what: str, name: str, is_text: Any) -> Tuple[str, str]:
    """The text of ``source`` (a path, or the text itself when ``is_text`` says so) and the
    file name errors give."""
    if isinstance(source, str) and is_text(source):
        return source, name
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        try:
            with open(path, encoding="utf-8") as f:
                return f.read(), path
        except OSError as e:
            from .errors import OutputError

            raise OutputError(f"cannot read {path}: {e.strerror or e}") from e
    raise ArgumentError(f"{what} takes a path or the text itself, not {type(source).__name__}")


def _progress(progress: Any) -> Tuple[Any, Any]:
    """The callback ``analyze`` passes down for ``progress=``, and the tqdm bar it draws on."""
    if callable(progress):
        return progress, None
    if not progress:
        return None, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        import warnings

        warnings.warn("progress=True draws a tqdm bar: pip install tqdm", stacklevel=3)
        return None, None
    bar = tqdm(desc="analysing", total=None, leave=False)

    def update(what: str, done: int, total: int) -> None:
        bar.set_description(what, refresh=False)
        if total:
            bar.total, bar.n = total, done
        bar.refresh()

    return update, bar


def _from_toml_text(text: str, plane: Optional[dict] = None) -> "Arm":
    arm = Arm._of(_native.Arm(text, "<toml>"))
    arm.plane = plane
    return arm


class Evaluation(dict):
    """The quantities at one configuration (scalars as ``float``, the rest as arrays;
    ``None`` where undefined, with ``reason`` saying why) or at k configurations (arrays
    stacked along a first axis of length k, NaN where undefined, ``reasons`` per row)."""

    reason: Optional[str]
    reasons: list


def _array_2d(q: Any, n: int, what: str) -> Tuple[np.ndarray, bool]:
    try:
        a = np.asarray(q)
    except (TypeError, ValueError) as e:
        raise ArgumentError(f"{what}: not an array of numbers: {e}") from None
    # numpy would drop the imaginary parts with only a warning
    if np.iscomplexobj(a):
        raise ArgumentError(f"{what}: complex values; give real joint values (take .real first if that is meant)")
    try:
        a = a.astype(np.float64, copy=False)
    except (TypeError, ValueError) as e:
        raise ArgumentError(f"{what}: not an array of numbers: {e}") from None
    if a.ndim == 1:
        return np.ascontiguousarray(a.reshape(1, -1)), True
    if a.ndim == 2:
        return np.ascontiguousarray(a), False
    raise ArgumentError(f"{what}: shape {a.shape}, give ({n},) or (k, {n})")


class Arm:
    """A planar arm: joints base to tip, a task and the criterion H to maximise.

    >>> import nullspace
    >>> arm = nullspace.Arm(joints=[nullspace.revolute(3.0), nullspace.revolute(2.5), nullspace.revolute(2.0)])
    >>> (arm.n, arm.m, arm.r)
    (3, 2, 1)
    >>> round(arm.evaluate([0.0, 1.0, -0.5])["manipulability"], 6)
    7.034453
    """

    _native: _native.Arm

    def __init__(
        self,
        joints: Sequence[Joint],
        task: str = "position",
        criterion: Optional[str] = None,
        parameters: Optional[Mapping[str, float]] = None,
        name: str = "Arm",
    ):
        values = []
        for key, v in (parameters or {}).items():
            where = f"parameters[{json.dumps(str(key))}]"
            v = _number(v, where)
            if isinstance(v, str):
                raise ArgumentError(f"{where} must be a number, not {v!r}")
            values.append((str(key), v))
        self._native = _native.Arm.from_parts(name, task, criterion, _joint_parts(list(joints)), values)

    #: For an arm read from URDF, where its plane lies (``Arm.from_urdf``); else ``None``.
    plane: Optional[dict] = None

    def __reduce__(self) -> tuple:
        # through the description: an arm pickles as its TOML and comes back equal
        return (_from_toml_text, (self.to_toml(), self.plane))

    def __eq__(self, other: object) -> bool:
        """Arms are equal when their descriptions are (``to_toml`` is canonical)."""
        return isinstance(other, Arm) and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash(self.to_toml())

    @classmethod
    def _of(cls, native: _native.Arm) -> "Arm":
        arm = cls.__new__(cls)
        arm._native = native
        return arm

    @classmethod
    def from_toml(cls, source: Union[str, os.PathLike]) -> "Arm":
        """An arm from a TOML description: a path, or the text itself (a string with a
        newline or an ``=`` in it, or nothing but blanks). Errors raise :class:`DescriptionError` with the line
        and column.

        >>> Arm.from_toml('[[joint]]\\nkind = "revolute"\\na = 1.0\\n' * 3).n
        3
        """
        text, file = _text_of(source, "from_toml", "<toml>", lambda s: not s.strip() or "\n" in s or "=" in s)
        return cls._of(_native.Arm(text, file))

    @classmethod
    def from_urdf(
        cls,
        source: Union[str, os.PathLike],
        base: Optional[str] = None,
        tip: Optional[str] = None,
        task: str = "position",
    ) -> "Arm":
        """The planar chain of a URDF file (a path, or the XML text itself) from the link
        ``base`` (default: the root link) to ``tip`` (default: the one leaf below it).
        Every revolute or continuous axis must be parallel and prismatic axes in the plane
        normal to them (offsets along the axes change nothing in the plane); fixed joints
        fold into the next joint. ``arm.plane`` says where the plane lies in the base link's
        frame: the task frame's ``origin`` (the first moving joint), its ``x``, ``y`` and
        ``normal`` axes, the chain's ``joints``, ``phi_offset`` (the tip link's angle is the
        pose task's φ plus it) and ``normal_offset`` (the tip's distance from the plane). Anything else raises :class:`DescriptionError` at the joint, saying why.
        """
        text, file = _text_of(source, "from_urdf", "<urdf>", lambda s: s.lstrip().startswith("<"))
        native, plane = _native.Arm.from_urdf(text, file, base, tip, task)
        arm = cls._of(native)
        arm.plane = plane
        return arm

    @classmethod
    def from_rtb(cls, robot: Any, task: str = "position", criterion: Optional[str] = None) -> "Arm":
        """An arm from a Robotics Toolbox robot (or its ETS) that is a planar chain of
        ``Rz``/``R`` and ``tx`` elements, fixed or variable. Anything else raises
        :class:`RtbError` naming the element."""
        from .rtb import joints_of

        import re

        name = re.sub(r"\W", "", str(getattr(robot, "name", "") or ""))
        if not name or not name[0].isalpha():
            name = "Arm"
        return cls(joints_of(robot, task), task=task, criterion=criterion, name=name)

    def to_toml(self) -> str:
        """The description as TOML (``Arm.from_toml`` reads it back)."""
        return self._native.to_toml()

    @property
    def name(self) -> str:
        """The struct name :meth:`codegen` writes."""
        return self._native.name

    @property
    def task(self) -> str:
        """``"position"`` (x, y) or ``"pose"`` (x, y, φ)."""
        return self._native.task

    @property
    def criterion(self) -> str:
        """The criterion H as an expression."""
        return self._native.criterion

    @property
    def n(self) -> int:
        """Joints."""
        return self._native.n

    @property
    def m(self) -> int:
        """Task coordinates."""
        return self._native.m

    @property
    def r(self) -> int:
        """Redundancy n − m."""
        return self.n - self.m

    @property
    def joints(self) -> list:
        """The joints, base to tip."""
        return [Joint(k, a, t, lim) for (k, a, t, lim) in self._native.joints]

    @property
    def parameters(self) -> dict:
        """Each parameter's value (``None`` where none is given)."""
        return dict(self._native.parameters)

    def __repr__(self) -> str:
        return f"Arm(name={self.name!r}, task={self.task!r}, n={self.n}, criterion={self.criterion!r})"

    def evaluate(self, q: Any, qd: Any = None, quantities: Optional[Iterable[str]] = None) -> Evaluation:
        """Every quantity of the table (or those named in ``quantities``) at ``q``.

        ``q`` of shape (n,) gives scalars as floats and arrays in their own shapes
        (``jacobian`` (m, n), ``task_hessians`` (m, n, n), ``null_basis`` (n, r), ...);
        ``q`` of shape (k, n) stacks each along a first axis of length k, computed in
        parallel with the GIL released. With ``qd`` (same shape as ``q``), J̇ and J̇θ̇ too.
        """
        names = None if quantities is None else [str(x) for x in quantities]
        # the size first: a (10**8, n) view (np.broadcast_to, say) costs nothing until copied
        try:
            shape = np.shape(q)
        except (TypeError, ValueError):
            shape = ()  # (ragged: refused with its reason below)
        self._native.check_rows(shape[0] if len(shape) == 2 else 1, qd is not None, names)
        q2, single = _array_2d(q, self.n, "q")
        qd2 = None
        if qd is not None:
            # (its rows are checked against q's with q's, once, in the native module)
            qd2, _ = _array_2d(qd, self.n, "qd")
        columns, values, reasons = self._native.evaluate(q2, qd2, names)
        out = Evaluation()
        at = 0
        for name, dims in columns:
            size = int(np.prod(dims)) if dims else 1
            block = values[:, at : at + size]
            at += size
            if single:
                v = block[0]
                if np.isnan(v).any():
                    out[name] = None
                elif not dims:
                    out[name] = float(v[0])
                else:
                    out[name] = v.reshape(dims).copy()
            else:
                out[name] = block.reshape((values.shape[0], *dims))
        out.reason = reasons[0] if single else None
        out.reasons = reasons
        return out

    def analyze(
        self,
        target: Optional[Sequence[float]] = None,
        circle: Optional[Tuple[float, float]] = None,
        line: Optional[Tuple[float, float, float, float]] = None,
        grid: Optional[int] = None,
        slice: Optional[Tuple[int, int]] = None,
        starts: Optional[str] = None,
        basis: Optional[str] = None,
        certify: Union[bool, float] = False,
        time_limit: Optional[float] = None,
        progress: Any = False,
    ) -> Study:
        """The study ``nullspace analyze`` runs, with its options as keywords: the
        self-motion manifold of ``target`` and its critical points, tracking along the
        circle ``(r, c)`` (Eq. 18; default ``(1, 3)``) or the ``line`` (x0, y0, x1, y1),
        the maps on a ``grid``² (default 256), ``slice`` (joints J, K numbered from 1, for
        n > 3), ``starts`` (``"all"`` or ``"maxima"``; default all for r ≤ 2, the maxima
        for r ≥ 3) and ``basis`` (``"pivoted"``, the default, or ``"adjugate"``): the
        defaults are the command line's, from one place. ``certify=True`` (or a time budget in seconds per system) proves
        the critical points and the algorithmic singular points too (a revolute base; the
        algorithmic points of position tasks only), adding any the search missed to its lists: the study's
        ``certificate`` then says what was proven. ``time_limit`` (seconds) skips the
        stages still to come once it is reached, and stops the one under way (the critical points are always found):
        the study's ``partial`` then says what was not done. Runs with the GIL released, and Ctrl-C
        stops it (``KeyboardInterrupt``). ``progress=True`` shows a tqdm bar (in notebooks
        and terminals) when tqdm is installed; a callable is called as
        ``progress(what, done, total)`` as the study moves on (``total`` 0 where there is
        no count)."""
        def numbers(xs: Any, what: str, count: Optional[int] = None) -> Optional[list]:
            if xs is None:
                return None
            try:
                vals = [float(x) for x in xs]
            except (TypeError, ValueError):
                raise ArgumentError(f"{what}: must be numbers, not {xs!r}") from None
            if count is not None and len(vals) != count:
                raise ArgumentError(f"{what}: {len(vals)} numbers, give {count}")
            return tuple(vals)

        def integer(x: Any, what: str) -> Optional[int]:
            if x is None:
                return None
            if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x < 0:
                raise ArgumentError(f"{what}: must be a whole number ≥ 0, not {x!r}")
            return int(x)

        def name(x: Any, what: str) -> Optional[str]:
            if x is not None and not isinstance(x, str):
                raise ArgumentError(f"{what}: must be a name (a str), not {x!r}")
            return x

        def seconds_of(x: Any, what: str) -> Optional[float]:
            if x is None:
                return None
            try:
                return float(x)
            except (TypeError, ValueError):
                raise ArgumentError(f"{what}: must be a number of seconds, not {x!r}") from None

        if slice is not None and (isinstance(slice, (str, bytes)) or not hasattr(slice, "__len__") or len(slice) != 2):
            raise ArgumentError(f"slice: give two joints (J, K), not {slice!r}")
        keywords = {
            "target": numbers(target, "target"),
            "circle": numbers(circle, "circle", 2),
            "line": numbers(line, "line", 4),
            "grid": integer(grid, "grid"),
            "slice": None if slice is None else [integer(x, "slice") for x in slice],
            "starts": name(starts, "starts"),
            "basis": name(basis, "basis"),
            "time_limit": seconds_of(time_limit, "time_limit"),
        }
        if certify is True or certify is False:
            seconds = None
        else:
            try:
                seconds = float(certify)
            except (TypeError, ValueError):
                raise ArgumentError(f"certify: give True, False or seconds, not {certify!r}") from None
        given = {k: v for k, v in keywords.items() if v is not None}
        if certify is not False:
            given["certify"] = certify
        # the call as the report quotes it
        provenance = "Arm.analyze(" + ", ".join(f"{k}={v!r}" for k, v in given.items()) + ")"
        callback, bar = _progress(progress)
        try:
            native = self._native.analyze(
                provenance, **{k: v for k, v in keywords.items() if v is not None},
                certify=certify is not False, seconds=seconds, progress=callback,
            )
        finally:
            if bar is not None:
                bar.close()
        return Study(native, self, given)

    def optimize(
        self,
        vary: Mapping[str, Tuple[float, float]],
        objective: Optional[str] = None,
        circle: Optional[Tuple[float, float]] = None,
        line: Optional[Tuple[float, float, float, float]] = None,
        phi: Optional[float] = None,
        max_total_length: Optional[float] = None,
        within_reach: bool = False,
        restarts: Optional[int] = None,
        iterations: Optional[int] = None,
        seed: Optional[int] = None,
        grid: Optional[int] = None,
        method: Optional[str] = None,
    ) -> "Optimum":
        """The design ``nullspace optimize`` finds: the variables of ``vary`` (a link length
        ``"aK"``, an offset ``"thetaK"``, K from 1 as in the TOML, or a parameter, each
        with ``(lo, hi)`` bounds) chosen to maximise ``objective`` (``"two_stage_margin"``,
        the default; ``"invertible_range"``, ``"sfs_fraction"``, ``"start_h"``, or a weighted sum such as
        ``"two_stage_margin + 0.1 * sfs_fraction"``) for the task along ``circle`` (default
        ``(1, 3)``) or ``line``, with Σ|a| at most ``max_total_length`` if given (and with ``within_reach``,
        for an all-revolute arm, the whole path within the reach Σ|a|).
        Nelder–Mead runs from ``restarts`` Halton points of the box (default 4, in
        parallel) for at most ``iterations`` each (default 60); ``seed`` picks the points.
        ``method="gradient"`` runs L-BFGS on the exact design gradient instead, for the
        differentiable objective ``"start_h"`` (H at the two-stage start).
        The defaults are the command line's. Runs with the GIL released; Ctrl-C stops it.

        >>> import nullspace
        >>> paper = nullspace.Arm.from_toml("examples/paper.toml")  # doctest: +SKIP
        >>> best = paper.optimize({"a3": (1.5, 3.0)}, restarts=1)  # doctest: +SKIP
        >>> best.terms["two_stage_margin"] > 0  # doctest: +SKIP
        True
        """
        from .optimize import Optimum

        if not isinstance(vary, Mapping) or not vary:
            raise ArgumentError(f"vary: give a mapping of names to (lo, hi), not {vary!r}")
        bounds = []
        for name, b in vary.items():
            try:
                lo, hi = (float(x) for x in b)
            except (TypeError, ValueError):
                raise ArgumentError(f"vary[{name!r}]: give (lo, hi), not {b!r}") from None
            bounds.append((str(name), lo, hi))
        native, x, value, terms, trace = self._native.optimize(
            bounds,
            objective=objective,
            circle=None if circle is None else tuple(float(v) for v in circle),
            line=None if line is None else tuple(float(v) for v in line),
            phi=phi,
            max_total_length=max_total_length,
            within_reach=bool(within_reach),
            restarts=restarts,
            iterations=iterations,
            seed=seed,
            grid=grid,
            method=method,
        )
        names = [b[0] for b in bounds]
        return Optimum(
            arm=Arm._of(native),
            values=dict(zip(names, x)),
            objective=value,
            terms=dict(terms),
            trace=[(r, e, tuple(xs), o) for r, e, xs, o in trace],
        )

    def codegen(self) -> str:
        """The Rust source ``nullspace codegen`` writes: the derive's attributes for
        this arm and the code the derive would emit."""
        return self._native.codegen()
