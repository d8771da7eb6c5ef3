"""The exceptions nullspace raises. Every one is a :class:`NullspaceError`; those caused by
what was passed in are also :class:`ValueError` (or :class:`OSError` for files), so
``except ValueError`` catches bad input as it would anywhere in Python.

>>> import nullspace
>>> try:
...     nullspace.Arm.from_toml('[[joint]]\\nkind = "revolut"\\na = 1.0\\n')
... except nullspace.DescriptionError as e:
...     print(e.line, e.column)
2 8
"""

from __future__ import annotations

from typing import Optional

__all__ = [
    "NullspaceError",
    "DescriptionError",
    "UnsupportedArmError",
    "ArgumentError",
    "AnalysisError",
    "OutputError",
    "ResourceError",
    "RtbError",
]


class NullspaceError(Exception):
    """Base class of every exception nullspace raises."""


class DescriptionError(NullspaceError, ValueError):
    """An arm description that is not valid: ``message`` says what is wrong and how to fix
    it, and where it is: in a TOML description, the ``file`` and the 1-based ``line`` and
    ``column`` of the offending token; in an arm built from keywords, ``field``, the
    keyword's path (``"joints[1].a"``, 0-based), with ``line`` and ``column`` 0.

    >>> import nullspace
    >>> try:
    ...     nullspace.Arm(joints=[nullspace.revolute(1.0), nullspace.Joint("hinge", 1.0), nullspace.revolute(1.0)])
    ... except nullspace.DescriptionError as e:
    ...     print(e.field)
    joints[1].kind
    """

    def __init__(self, message: str, file: str = "<arm>", line: int = 0, column: int = 0, field: Optional[str] = None):
        # every part in args, so that the exception pickles with them
        super().__init__(message, file, line, column, field)
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.field = field

    def __str__(self) -> str:
        if self.field is not None:
            return f"{self.field}: {self.message}"
        if self.line:
            return f"{self.file}:{self.line}:{self.column}: {self.message}"
        return self.message


class UnsupportedArmError(NullspaceError, ValueError):
    """A valid arm that this call cannot take: more joints than the analysis is built
    for, or a parameter without a value."""


class ArgumentError(NullspaceError, ValueError):
    """An argument out of range for this arm: a configuration of the wrong length or with
    a value that is not finite, a target with too many coordinates, an unknown quantity."""


class AnalysisError(NullspaceError, RuntimeError):
    """The analysis stopped without a result (a target out of reach, say)."""


class OutputError(NullspaceError, OSError):
    """A file could not be read or written; nothing partial is left behind."""


class ResourceError(NullspaceError, MemoryError):
    """A request that needs more memory than the machine has available (a batch of
    evaluations too large to hold, say), refused before anything was allocated; the
    message gives the estimate and what would fit."""


class RtbError(NullspaceError, ValueError):
    """A Robotics Toolbox model that is not a planar chain of ``Rz`` and ``tx``."""
