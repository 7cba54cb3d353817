"""Schema of the `mapping` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class MappingConfig:
    voxel_size: float = 0.05
