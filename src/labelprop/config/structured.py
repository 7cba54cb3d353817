"""The schema's dataclasses as values: built from the composed config's plain dicts for the
library, and as an OmegaConf node Hydra can merge into.

The schema's groups are frozen so a stage cannot change a setting it was handed; OmegaConf
marks frozen dataclasses read-only, which would also refuse the config files and overrides
Hydra merges into the schema, so `writable_schema` lifts that flag on the composition node only.
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Mapping, TypeVar

from omegaconf import DictConfig, OmegaConf

T = TypeVar("T")


class StructuredConfigError(ValueError):
    """A dict handed to `structured` has a key its schema dataclass does not define."""


def structured(cls: type[T], data: Mapping, where: str = "") -> T:
    """`cls` (a schema dataclass) filled from `data`, nested dataclasses included; keys `data`
    leaves out keep the schema's default. `where` (a dotted key) names the group in errors."""
    if isinstance(data, cls):
        return data
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise StructuredConfigError(
            f"{where or cls.__name__}: no such key(s) {unknown} in the schema ({cls.__name__}); known: {sorted(names)}"
        )
    values = {}
    for key, value in data.items():
        kind = hints[key]
        if dataclasses.is_dataclass(kind) and isinstance(value, Mapping):
            value = structured(kind, value, f"{where}.{key}" if where else key)
        values[key] = value
    return cls(**values)


def with_values(cls: type[T], values: Mapping[str, object], where: str = "") -> T:
    """`cls` at the schema's defaults with the given dotted keys (inside the group, e.g.
    "icp.scale") set; for tests and benchmarks that vary one setting."""
    data = dataclasses.asdict(cls())
    for key, value in values.items():
        node = data
        *path, last = key.split(".")
        for part in path:
            node = node[part]
        node[last] = value
    return structured(cls, data, where)


def writable_schema(cls: type) -> DictConfig:
    """OmegaConf node of `cls` with the read-only flag of its frozen groups lifted."""
    node = OmegaConf.structured(cls)
    _lift_readonly(node)
    return node


def _lift_readonly(node: DictConfig) -> None:
    OmegaConf.set_readonly(node, None)
    for key in node.keys():
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _lift_readonly(child)
