"""Schema of the `report` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class ReportConfig:
    figure_frames: int = 4  # frames shown per sequence in data figures
