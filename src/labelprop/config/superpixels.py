"""Schema of the `superpixels` config group."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class SuperpixelsConfig:
    method: str = "planes"
