"""Schema of the `segmentation` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class SegmentationConfig:
    method: str = "consistent"
