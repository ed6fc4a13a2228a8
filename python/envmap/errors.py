"""envmap's exception types.

Every error envmap raises on bad input is an :class:`EnvmapError`; the subclasses also derive
from the builtin type a Python user would catch for that kind of problem.
"""

from __future__ import annotations

__all__ = ["EnvmapError", "EnvmapFileNotFoundError", "EnvmapIOError", "InvalidInputError"]


class EnvmapError(Exception):
    """Base class of every exception envmap raises."""


class InvalidInputError(EnvmapError, ValueError):
    """An argument, array, scene field or file content outside what is accepted."""


class EnvmapIOError(EnvmapError, OSError):
    """A file could not be read or written, or is corrupt."""


class EnvmapFileNotFoundError(EnvmapIOError, FileNotFoundError):
    """A file named by the caller does not exist."""
