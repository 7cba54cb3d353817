"""Schema of the `poses` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class PosesConfig:
    method: str = "gt"  # gt: the frame store's ground truth
