"""File formats: the frame store every stage reads, images, label maps and pose files."""

from labelprop.io.atomic import atomic_directory, atomic_path, atomic_write_text
from labelprop.io.framestore import FrameStore, FrameStoreWriter, SequenceMeta
from labelprop.io.images import (
    read_color,
    read_depth_mm,
    read_label,
    read_uint16,
    write_color,
    write_depth_mm,
    write_label,
    write_uint16,
)
from labelprop.io.tum_trajectory import read_tum_poses, write_tum_poses

__all__ = [
    "FrameStore",
    "FrameStoreWriter",
    "SequenceMeta",
    "atomic_directory",
    "atomic_path",
    "atomic_write_text",
    "read_color",
    "read_depth_mm",
    "read_label",
    "read_uint16",
    "read_tum_poses",
    "write_color",
    "write_depth_mm",
    "write_label",
    "write_uint16",
    "write_tum_poses",
]
