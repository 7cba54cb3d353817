"""Schema of the `dataset` group: where sequences come from and how they are read."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, Optional


@dataclass
class DatasetConfig:
    name: str = "synthetic"  # synthetic | sun3d | nyu | tum | sevenscenes
    root: Optional[str] = None  # folder holding the real dataset (unused for synthetic)
    seed: int = 0  # combined with each sequence's seed: same seeds, same bytes
    render: Dict[str, Any] = field(default_factory=dict)  # SyntheticSettings fields (synthetic only)
    annotation_boundary_px: int = 0  # synthetic keyframes: leave this many pixels unlabelled at class borders
