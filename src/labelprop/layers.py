"""The library's layers, bottom first: a module imports only from layers below its own, or from
its own package. Reading the list top to bottom reads the project from what a user runs down to
what every stage stands on; tests/test_layers.py fails on an import that goes up or sideways.

Packages of one layer do not import each other, so each can be read, tested and changed without
the others of its layer.
"""

from __future__ import annotations

LAYERS: tuple[tuple[str, ...], ...] = (
    # foundations: errors, array and memory helpers, thread and data-location policy, quoted numbers
    ("errors", "arrays", "memory", "logs", "open3d_threads", "shared_data", "paper_numbers", "layers"),
    # camera geometry, class sets, label metrics
    ("geometry", "classes", "metrics"),
    ("bootstrap",),  # intervals over per-frame metrics
    ("io",),  # every file format: the frame store, images, trajectories, tables, propagated labels
    # the config schema; the text tooling of pages and generated blocks; keyframe splits
    ("config", "reporting", "split"),
    ("labelme", "crf"),  # LabelMe files; CRF inference on pixels and points
    ("datasets",),  # readers of real datasets, the synthetic world, ingest, annotation
    ("poses", "superpixels", "segmentation", "propagation"),  # paper 1's stages, and paper 2's segments
    ("semantics", "calibration", "nets"),  # segment classifiers, confidence calibration, SegNet
    ("mapping",),  # paper 2's labelled voxel maps
    ("suggest", "realism", "evaluation"),  # frames to annotate, sensor realism, the papers' tables
    ("studies", "viewer"),  # experiments built on the tables; the review page
    ("figures",),
    ("cli",),  # the `labelprop` command
)


def layer_of(module: str) -> int:
    """The layer of a dotted module name inside labelprop ('labelprop.io.images' -> 3)."""
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else ""
    for index, names in enumerate(LAYERS):
        if top in names:
            return index
    raise KeyError(f"{module}: its top-level name {top!r} is in no layer of labelprop.layers.LAYERS")
