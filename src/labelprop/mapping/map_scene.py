"""One sequence's mapping job: build both maps, score them, write arrays, PLYs and metrics."""

from __future__ import annotations

import json

import numpy as np

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingConfig
from labelprop.io.atomic import atomic_write_text
from labelprop.mapping.map_files import write_labelled_ply, write_map_arrays
from labelprop.mapping.semantic_map import build_maps
from labelprop.semantics.training_sets import effective_protocol, test_frames


def map_sequence(
    store, poses, features, segments, classifier, mapping: MappingConfig, classes: ClassSet, n_scenes: int, outputs
) -> dict:
    """outputs: .arrays (npz), .metrics (json), .ply (ours), .baseline_ply. Returns the metrics."""
    protocol = mapping.classifier.protocol
    keyframes = [store.frame_ids.index(k) for k in store.keyframes]
    tests = test_frames(len(store.frame_ids), keyframes, protocol, n_scenes)
    maps, confusion = build_maps(store, poses, features, segments, classifier, mapping, tests)
    fused = maps.fused
    write_map_arrays(
        outputs.arrays,
        {
            "centroid": fused.centroid,
            "color": fused.color,
            "count": fused.count,
            "truth": maps.truth,
            "baseline": maps.baseline,
            "ours": maps.ours,
        },
    )
    write_labelled_ply(outputs.ply, fused.centroid, maps.ours, classes.colors, classes.names)
    write_labelled_ply(outputs.baseline_ply, fused.centroid, maps.baseline, classes.colors, classes.names)
    metrics = {
        "baseline": maps.accuracy(maps.baseline),
        "ours": maps.accuracy(maps.ours),
        "oracle": maps.accuracy(maps.oracle),
        "truth_counts": np.bincount(maps.truth, minlength=len(classes)).tolist(),  # voxels per true class
        "voxels": fused.n_voxels,
        "voxels_with_truth": int(np.sum(maps.truth > 0)),
        "fused_pixels": int(len(fused.voxel)),
        "crf_seconds": maps.crf_seconds,
        "protocol": effective_protocol(protocol, n_scenes),
        "test_frames": len(tests),
        "confusion": confusion.tolist(),
    }
    atomic_write_text(outputs.metrics, json.dumps(metrics, indent=1) + "\n")
    return metrics
