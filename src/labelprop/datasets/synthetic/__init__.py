"""Synthetic RGB-D sequences: procedural furnished rooms, ray cast with Open3D, seen by a
hand-held Kinect-like camera. The built-in dataset, so the pipeline runs with no download.

    scene = build_scene(seed, settings)
    for frame in render_sequence(scene, n_frames, seed, settings): ...
"""

from labelprop.datasets.synthetic.layout import RAW_CLASS_NAMES
from labelprop.datasets.synthetic.render import SyntheticFrame, render_sequence
from labelprop.datasets.synthetic.scene import SyntheticScene, build_scene
from labelprop.datasets.synthetic.settings import SyntheticSettings

__all__ = [
    "RAW_CLASS_NAMES",
    "SyntheticFrame",
    "SyntheticScene",
    "SyntheticSettings",
    "build_scene",
    "render_sequence",
]
