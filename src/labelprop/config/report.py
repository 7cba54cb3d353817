"""Schema of the `report` config group."""

from __future__ import annotations

from dataclasses import dataclass

from labelprop.config.bounds import bounded


@dataclass
class ReportConfig:
    figure_frames: int = bounded(4, ge=1)  # frames shown per sequence in data figures
