"""Class sets: names, colours, and the dataset object names that map to each class id."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from labelprop.errors import InputError

CLASS_SET_DIR = Path(__file__).resolve().parents[2] / "config" / "classes"  # of the checkout
INSTANCE_SUFFIX = re.compile(r"[\s_:#-]*\d+$")


def normalise_name(raw: str) -> str:
    """'Chair:3', 'chair 2', ' CHAIR' -> 'chair' (LabelMe/SUN3D names carry instance suffixes)."""
    name = raw.strip().lower()
    stripped = INSTANCE_SUFFIX.sub("", name)
    return stripped or name


@dataclass(frozen=True)
class ClassSet:
    name: str
    names: tuple[str, ...]
    colors: tuple[tuple[int, int, int], ...]
    raw_to_id: dict

    @classmethod
    def from_dict(cls, config: dict, where=None) -> "ClassSet":
        """The class set of a config/classes/ entry; `where` (its file) is named in errors.

        Class ids are list positions and names are how every reader finds a class, so a name
        given twice (two ids for one class) or a raw name under two classes is refused."""
        names, colors, raw_to_id = [], [], {}
        for class_id, entry in enumerate(config["classes"]):
            name = entry["name"]
            if name in names:
                raise InputError(
                    where,
                    f"class set {config['name']!r}: class name {name!r} is given twice (ids {names.index(name)} "
                    f"and {class_id}); every class needs its own name: merge the two entries or rename one",
                )
            names.append(name)
            colors.append(tuple(int(c) for c in entry["color"]))
            for raw in [name, *entry.get("raw", [])]:
                key = normalise_name(raw)
                if raw_to_id.get(key, class_id) != class_id:
                    raise InputError(
                        where,
                        f"class set {config['name']!r}: raw name {raw!r} maps to two classes "
                        f"({names[raw_to_id[key]]!r} and {name!r}); keep it under one of them",
                    )
                raw_to_id[key] = class_id
        return cls(config["name"], tuple(names), tuple(colors), raw_to_id)

    def __len__(self) -> int:
        return len(self.names)

    @property
    def palette(self) -> list[tuple[int, int, int]]:
        return list(self.colors)

    def id_of(self, raw: str, where=None) -> int:
        """Class id of a dataset object name; InputError (naming `where`) if it is not mapped."""
        key = normalise_name(raw)
        if key not in self.raw_to_id:
            raise InputError(
                where,
                f"object name {raw!r} is not in class set {self.name!r}; "
                "add it to a class's raw list in config/classes/",
            )
        return self.raw_to_id[key]

    def lookup_table(self, id_to_raw: dict[int, str], where=None) -> np.ndarray:
        """uint8 table mapping instance ids to class ids, for label maps from instance maps."""
        table = np.zeros(max(id_to_raw, default=0) + 1, dtype=np.uint8)
        for instance, raw in id_to_raw.items():
            table[instance] = self.id_of(raw, where)
        return table

    def colorize(self, labels: np.ndarray) -> np.ndarray:
        return np.asarray(self.colors, dtype=np.uint8)[labels]


def load_class_set(value: str) -> ClassSet:
    """A class set by name (config/classes/<name>.yaml) or by path to such a YAML file."""
    path = Path(value)
    if not path.is_file():
        path = CLASS_SET_DIR / f"{value}.yaml"
    if not path.is_file():
        raise InputError(path, f"class set {value!r} not found (give a name in config/classes/ or a YAML path)")
    return ClassSet.from_dict(yaml.safe_load(path.read_text()))
