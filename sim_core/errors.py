"""Errors that name the field and the value at fault, for files, commands and runs."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

# levels of mappings and lists a document may have: real ones use about ten; far deeper ones
# would run the recursive parsers, validators and repr into Python's recursion limit
MAX_NESTING = 64
NESTED_TOO_DEEPLY = f"nested too deeply: more than {MAX_NESTING} levels of objects and lists"
_CUT = "(nested too deeply to show)"


class GlideStationError(ValueError):
    """Bad input: ``field`` is a dotted path, ``value`` what was given."""

    def __init__(self, field: str, value: Any, message: str) -> None:
        if hasattr(value, "tolist"):  # numpy scalars and arrays read as plain numbers
            value = value.tolist()
        self.field = field
        self.value = value
        self.message = message
        try:
            shown = repr(value)
        except RecursionError:
            shown = repr(jsonable(value))
        super().__init__(f"{field}: {message} (got {shown})")

    def as_dict(self) -> dict[str, Any]:
        return {"field": self.field, "value": jsonable(self.value), "message": self.message}


class VehicleError(GlideStationError):
    """A vehicle file or custom vehicle that does not validate."""

    def __init__(self, field: str, value: Any, message: str, source: str = "") -> None:
        self.source = source
        super().__init__(field, value, message)
        if source:
            self.args = (f"{source}: {self.args[0]}",)


class CommandError(GlideStationError):
    """An actuator command the vehicle does not have, or one outside its travel."""


class SimulationError(RuntimeError):
    """A run that could not go on (diverged, mass matrix broke down); the reason says why."""

    def __init__(self, reason: str, t: float) -> None:
        self.reason = reason
        self.t = t
        super().__init__(f"simulation stopped at t = {t:.2f} s: {reason}")


def field_path(loc: tuple[Any, ...], tags: frozenset[str], whole: str) -> str:
    """A pydantic error location as a dotted path, ``[i]`` for list items; the discriminator
    tags pydantic puts in the path (``tags``) left out; ``whole`` for the document itself."""
    out = ""
    for p in loc:
        if isinstance(p, int):
            out += f"[{p}]"
        elif p not in tags:
            out += ("." if out else "") + str(p)
    return out or whole


def jsonable(v: Any, _level: int = 0) -> Any:
    """A value as JSON can carry it: plain types as they are, containers item by item, cut
    below ``MAX_NESTING`` levels (so that any value can be shown in an error)."""
    if isinstance(v, str | int | float | bool) or v is None:
        return v
    if isinstance(v, list | tuple | Mapping) and _level >= MAX_NESTING:
        return _CUT
    if isinstance(v, list | tuple):
        return [jsonable(x, _level + 1) for x in v]
    if isinstance(v, Mapping):
        return {str(k): jsonable(x, _level + 1) for k, x in v.items()}
    return repr(v)


def too_deep(doc: Any, whole: str) -> str | None:
    """The path of the first mapping or list nested more than ``MAX_NESTING`` levels deep in
    ``doc`` (``whole`` for the document itself), or None; iterative, for documents of any depth."""
    stack: list[tuple[Any, tuple[Any, ...]]] = [(doc, ())]
    while stack:
        v, loc = stack.pop()
        if isinstance(v, Mapping):
            children = list(v.items())
        elif isinstance(v, list | tuple):
            children = list(enumerate(v))
        else:
            continue
        if len(loc) == MAX_NESTING:
            return field_path(loc, frozenset(), whole)
        stack.extend((x, (*loc, k)) for k, x in reversed(children))  # in document order
    return None
