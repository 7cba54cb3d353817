"""Temporally consistent segmentation (paper 2, section 3), the StreamGBH baseline and the
supervoxel metrics of Table 1."""

from labelprop.segmentation.consistent import (
    SEGMENTATIONS,
    consistent_frames,
    poses_for_store,
    segment_sequence,
    segment_sequences,
)
from labelprop.segmentation.segment_files import SegmentedSequence, read_segments, write_segments

__all__ = [
    "SEGMENTATIONS",
    "SegmentedSequence",
    "consistent_frames",
    "poses_for_store",
    "read_segments",
    "segment_sequence",
    "segment_sequences",
    "write_segments",
]
