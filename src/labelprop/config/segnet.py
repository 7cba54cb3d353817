"""Schema of the `segnet` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class SegnetConfig:
    name: str = "cpu"
