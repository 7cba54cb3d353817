"""Schema of the `classes` group: a class set is an ordered list of classes (id = position)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from labelprop.config.bounds import bounded


@dataclass
class ClassEntry:
    name: str = "???"
    color: List[int] = bounded(default_factory=lambda: [0, 0, 0], ge=0, le=255)
    raw: List[str] = field(default_factory=list)  # dataset object names that map to this class


@dataclass
class ClassSetConfig:
    name: str = "???"
    classes: List[ClassEntry] = field(default_factory=list)  # classes[0] is unknown / unlabelled


@dataclass
class ClassesConfig:
    propagation: ClassSetConfig = field(default_factory=ClassSetConfig)  # paper 1's 11 classes
    mapping: ClassSetConfig = field(default_factory=ClassSetConfig)  # paper 2's NYU classes
