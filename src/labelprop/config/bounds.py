"""Allowed ranges of the schema's numbers, declared on the field beside its default.

`potts: float = bounded(5.0, ge=0.0)` is a dataclass field whose value must be >= 0; on a list
field every element must be. `check_bounds` walks a composed config against the schema and names
the first value out of range by its dotted key, so a bad override stops the run before any job
instead of failing inside one (or silently: alpha-expansion needs a non-negative Potts weight).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass
from typing import Iterator, Mapping


@dataclass(frozen=True)
class Bounds:
    """A closed or open interval; None: unbounded on that side."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def holds(self, value) -> bool:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def __str__(self) -> str:
        if self.high is None:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.low is None:
            return f"{'<' if self.high_open else '<='} {self.high:g}"
        return f"in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"


def bounded(
    default=dataclasses.MISSING,
    *,
    default_factory=dataclasses.MISSING,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    lt: float | None = None,
):
    """A dataclass field with this default whose value (each element, for a list) lies in the range
    given by ge/gt (lower bound, inclusive/exclusive) and le/lt (upper bound)."""
    bounds = Bounds(
        low=gt if gt is not None else ge,
        high=lt if lt is not None else le,
        low_open=gt is not None,
        high_open=lt is not None,
    )
    return dataclasses.field(default=default, default_factory=default_factory, metadata={"bounds": bounds})


def _dataclass(hint):
    """The dataclass `hint` names, directly or as List[...] / Optional[...] of one."""
    if dataclasses.is_dataclass(hint):
        return hint
    for arg in typing.get_args(hint):
        if dataclasses.is_dataclass(arg):
            return arg
    return None


def violations(cls, data: Mapping, prefix: str = "") -> Iterator[str]:
    """'<dotted key>: must be <range>, found <value>' for every value of `data` (a composed group)
    outside the range its schema field declares, nested groups and lists of groups included."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if f.name not in data:
            continue
        key, value = f"{prefix}{f.name}", data[f.name]
        nested = _dataclass(hints[f.name])
        if nested is not None and isinstance(value, Mapping):
            yield from violations(nested, value, key + ".")
        elif nested is not None and isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, Mapping):
                    yield from violations(nested, item, f"{key}[{i}].")
        elif (bounds := f.metadata.get("bounds")) is not None:
            items = enumerate(value) if isinstance(value, list) else [(None, value)]
            for i, item in items:
                if item is not None and not bounds.holds(item):
                    where = key if i is None else f"{key}[{i}]"
                    yield f"{where}: must be {bounds}, found {item!r}; give {key} a value {bounds}"
