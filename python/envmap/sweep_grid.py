"""The grid of a sweep: JSON-pointer edits of a scene document, checked before any work.

A grid maps JSON pointers (RFC 6901) into a scene file's document to lists of values:
``{"/objects/0/material/ior": [1.1, 1.3, 1.5], "/camera/eye": [[0, 1, 5], [0, 1, 8]]}``. Its
points are the full product of the axes (the first axis outermost, as ``itertools.product``),
or with ``zip=True`` the axes read side by side. Each point is the document with its values
written at their pointers; the C++ reader then reads it as it reads any file.

Checking (:meth:`Grid.check`) happens once, before any point is computed, and names the pointer:
a pointer that names no field of the document (nor a field the reader fills with a default),
a value of another JSON type than the field holds (a string for a number, a 2-vector for a
3-vector), an empty grid or axis, axes of unequal length with ``zip=True``. A value of the right
type but outside the field's range (an IOR of 0) is not refused here: that point becomes a row
holding the reader's message.
"""

from __future__ import annotations

import difflib
import itertools
import json
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from envmap.errors import InvalidInputError

__all__ = ["Grid", "get_pointer", "parse_pointer", "set_pointer"]


def parse_pointer(pointer: str) -> list[str]:
    """The reference tokens of a JSON pointer (``~1`` is ``/``, ``~0`` is ``~``)."""
    if not isinstance(pointer, str) or not pointer.startswith("/"):
        raise InvalidInputError(
            f'grid: {pointer!r}: expected a JSON pointer such as "/objects/0/material/ior" '
            "(RFC 6901: it starts with '/')"
        )
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer[1:].split("/")]


_MISSING = object()


def _child(container: Any, token: str) -> Any:
    """``container[token]`` for a JSON object or array, or _MISSING."""
    if isinstance(container, dict):
        return container.get(token, _MISSING)
    if isinstance(container, list) and token.isdigit() and (token == "0" or token[0] != "0"):
        index = int(token)
        return container[index] if index < len(container) else _MISSING
    return _MISSING


def get_pointer(document: Any, pointer: str) -> Any:
    """The value at ``pointer``, or KeyError naming the first token that is not there."""
    value = document
    tokens = parse_pointer(pointer)
    for depth, token in enumerate(tokens):
        child = _child(value, token)
        if child is _MISSING:
            raise KeyError("/" + "/".join(tokens[: depth + 1]))
        value = child
    return value


def set_pointer(document: Any, pointer: str, value: Any) -> None:
    """Writes ``value`` at ``pointer`` in place, making missing JSON objects on the way (a
    missing array element is an error: there is no default to make it from)."""
    tokens = parse_pointer(pointer)
    container = document
    for depth, token in enumerate(tokens[:-1]):
        child = _child(container, token)
        if child is _MISSING:
            if not isinstance(container, dict):
                raise KeyError("/" + "/".join(tokens[: depth + 1]))
            child = container[token] = {}
        container = child
    last = tokens[-1]
    if isinstance(container, dict):
        container[last] = value
    elif _child(container, last) is not _MISSING:
        container[int(last)] = value
    else:
        raise KeyError(pointer)


def _kind(value: Any) -> str:
    """The JSON type of a value, as the messages name it."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "an object"
    return "null"


def _is_vector(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(_kind(v) == "a number" for v in value)


def _type_problem(value: Any, reference: Any) -> str | None:
    """What is wrong with ``value``'s type where the document holds ``reference``, or None."""
    if reference is None:
        return None
    expected = _kind(reference)
    if _kind(value) != expected:
        return f"expected {expected} (as the scene holds: {json.dumps(reference)})"
    if _is_vector(reference) and not (_is_vector(value) and len(value) == len(reference)):
        return f"expected an array of {len(reference)} numbers"
    return None


def _json_value(pointer: str, value: Any) -> Any:
    """``value`` as plain JSON (tuples become lists, numpy scalars numbers), or an error."""
    try:
        return json.loads(json.dumps(value, allow_nan=False, default=_numpy_to_json))
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"grid: {pointer}: {value!r} is not a JSON value ({exc})") from None


def _numpy_to_json(value: Any) -> Any:
    tolist = getattr(value, "tolist", None)
    if tolist is None:
        raise TypeError(f"{type(value).__name__} is not JSON serializable")
    return tolist()


@dataclass(frozen=True)
class Grid:
    """The axes of a sweep and its points, in grid order.

    Attributes:
        pointers: the JSON pointers, one per axis, in the order given.
        values: per axis, its values as plain JSON.
        zip: the axes are read side by side rather than as their product.
    """

    pointers: tuple[str, ...]
    values: tuple[tuple[Any, ...], ...]
    zip: bool = False

    @classmethod
    def make(cls, grid: Mapping[str, Sequence[Any]], zip: bool = False) -> Grid:
        """The grid of ``{pointer: [values...]}``, its shape checked (not yet its fields)."""
        if not isinstance(grid, Mapping):
            raise InvalidInputError(
                f"grid: expected an object {{json_pointer: [values...]}}, got {type(grid).__name__}"
            )
        if not grid:
            raise InvalidInputError("grid: empty: give at least one {json_pointer: [values...]}")
        pointers, values = [], []
        for pointer, axis in grid.items():
            parse_pointer(pointer)
            if isinstance(axis, (str, bytes, Mapping)) or not isinstance(axis, Sequence):
                raise InvalidInputError(
                    f"grid: {pointer}: expected a list of values, got {type(axis).__name__}"
                )
            if not axis:
                raise InvalidInputError(f"grid: {pointer}: an empty list of values")
            pointers.append(pointer)
            values.append(tuple(_json_value(pointer, v) for v in axis))
        if zip and len({len(v) for v in values}) > 1:
            lengths = ", ".join(
                f"{p}: {len(v)}" for p, v in itertools.zip_longest(pointers, values)
            )
            raise InvalidInputError(f"grid: zip=True needs axes of equal length, got {lengths}")
        return cls(tuple(pointers), tuple(values), bool(zip))

    @property
    def shape(self) -> tuple[int, ...]:
        """Values per axis (one number with ``zip``)."""
        return (len(self.values[0]),) if self.zip else tuple(len(v) for v in self.values)

    def __len__(self) -> int:
        count = 1
        for n in self.shape:
            count *= n
        return count

    def points(self) -> Iterator[tuple[Any, ...]]:
        """Each point's values (one per axis), in grid order."""
        if self.zip:
            return iter(zip(*self.values))
        return itertools.product(*self.values)

    def point(self, index: int) -> tuple[Any, ...]:
        """The values of the point at ``index`` in grid order."""
        if not 0 <= index < len(self):
            raise IndexError(f"point {index} of a grid of {len(self)}")
        if self.zip:
            return tuple(axis[index] for axis in self.values)
        point = []
        for axis in reversed(self.values):  # the last axis varies fastest
            index, k = divmod(index, len(axis))
            point.append(axis[k])
        return tuple(reversed(point))

    def check(
        self,
        document: Mapping[str, Any],
        canonical: Mapping[str, Any],
        reader_knows: Callable[[str, Any], bool] | None = None,
    ) -> None:
        """Refuses, naming the pointer, an axis whose pointer names no field of ``document``
        (``canonical`` is the same scene as the writer writes it, every default spelt out) or
        whose values are of another type than the field's. A field in neither (one the writer
        leaves out at its default, such as ``/environment/scale``) is accepted if
        ``reader_knows(pointer, first value)``: the reader does not call it unknown."""
        for pointer, values in zip(self.pointers, self.values):
            try:
                reference = _reference(document, canonical, pointer)
            except InvalidInputError:
                if reader_knows is None or not reader_knows(pointer, values[0]):
                    raise
                reference = None
            for value in values:
                problem = _type_problem(value, reference)
                if problem:
                    raise InvalidInputError(f"grid: {pointer}: {json.dumps(value)}: {problem}")

    def document(self, base: Mapping[str, Any], point: Sequence[Any]) -> dict[str, Any]:
        """``base`` with one point's values written at their pointers: a new document that
        copies only the objects and arrays on the pointers' paths and shares the rest with
        ``base`` (neither is changed afterwards; the reader only reads)."""
        document = dict(base)
        for pointer, value in zip(self.pointers, point):
            _write_copying(document, parse_pointer(pointer), value)
        return document


def _write_copying(document: dict[str, Any], tokens: list[str], value: Any) -> None:
    """``set_pointer`` on a document whose containers on the path are copied first."""
    container: Any = document
    for token in tokens[:-1]:
        child = _child(container, token)
        if child is _MISSING:
            if not isinstance(container, dict):
                raise KeyError("/" + "/".join(tokens))
            child = {}
        else:
            child = dict(child) if isinstance(child, dict) else list(child)
        container[token if isinstance(container, dict) else int(token)] = child
        container = child
    if isinstance(container, dict):
        container[tokens[-1]] = value
    else:
        container[int(tokens[-1])] = value


def _reference(document: Mapping[str, Any], canonical: Mapping[str, Any], pointer: str) -> Any:
    """The value the scene holds at ``pointer`` (as written, else its default), or an error
    naming the pointer and the fields that are there."""
    try:
        return get_pointer(document, pointer)
    except KeyError:
        pass
    try:
        return get_pointer(canonical, pointer)
    except KeyError as missing:
        (where,) = missing.args
    tokens = parse_pointer(where)
    parent_pointer = "/" + "/".join(tokens[:-1]) if len(tokens) > 1 else ""
    parent = get_pointer(canonical, parent_pointer) if parent_pointer else canonical
    if isinstance(parent, list):
        detail = (
            f"{parent_pointer or 'the document'} has {len(parent)} elements (0..{len(parent) - 1})"
        )
    elif isinstance(parent, dict):
        fields = sorted(k for k in parent if not k.startswith("$"))
        near = difflib.get_close_matches(tokens[-1], fields, n=1)
        hint = f' (did you mean "{near[0]}"?)' if near else ""
        detail = f'no field "{tokens[-1]}"{hint}; {parent_pointer or "the document"} has ' + (
            ", ".join(f'"{k}"' for k in fields)
        )
    else:
        detail = f"{parent_pointer} is {_kind(parent)}, which has no fields"
    raise InvalidInputError(f"grid: {pointer}: names no field of the scene: {detail}")
