"""Schema of the `propagation` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class PropagationConfig:
    method: str = "projection"
    potts: float = 2.5
