"""The names of every enum envmap knows, from the C++ core's name tables.

Each enum's names are written once, in its table beside the enum in the C++ core
(``cpp/envmap/core/name_table.h``); scene files, the bindings, this package and the command line
all read them from there. :data:`NAMES` maps a kind to its names in table order::

    >>> envmap.names.NAMES["filter"]
    ('nearest', 'bilinear', 'trilinear', 'area')

:func:`check` raises :class:`envmap.InvalidInputError` in the one message style every parser of
envmap uses: ``unknown filter "bilnear" (did you mean "bilinear"?); expected one of ...``.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from envmap import _core
from envmap.errors import InvalidInputError

__all__ = ["NAMES", "check", "names"]

NAMES: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {str(kind): tuple(str(n) for n in values) for kind, values in _core.NAMES.items()}
)
"""Kind (``"filter"``, ``"mode"``, ``"aov"``, ``"label"``, ``"parallax"``, ``"file_layout"``,
``"map_layout"``, ``"material"``, ``"object"``, ``"role"``, ``"sh_window"``, ``"surface_mapping"``, ``"texenv"``,
``"texgen"``, ``"tone_curve"``, ``"builtin_environment"``) -> its names, in table order."""


def names(kind: str) -> tuple[str, ...]:
    """The names of ``kind`` (a key of :data:`NAMES`), in table order."""
    return NAMES[kind]


def check(kind: str, name: object, prefix: str = "") -> str:
    """Returns ``name`` if it is one of ``kind``'s names; otherwise raises
    :class:`envmap.InvalidInputError` ``<prefix>unknown <what> "<name>" ...`` (or, for a value
    that is not a string, ``<prefix>expected one of "a", "b", got <value>``)."""
    if not isinstance(name, str):
        listed = ", ".join(f'"{n}"' for n in NAMES[kind])
        raise InvalidInputError(f"{prefix}expected one of {listed}, got {name!r}")
    _core.check_name(kind, name, prefix)
    return name
