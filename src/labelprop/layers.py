"""The library's layers, bottom first: a module imports only from layers below its own, or from
its own package. Reading the list top to bottom reads the project from what a user runs down to
what every stage stands on; tests/test_layers.py fails on an import that goes up or sideways.

Packages of one layer do not import each other, so each can be read, tested and changed without
the others of its layer.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Layer:
    names: tuple[str, ...]  # top-level modules and packages of labelprop
    holds: str  # what the layer is for, for docs/development.md's map


LAYER_LIST: tuple[Layer, ...] = (
    Layer(
        (
            "errors",
            "arrays",
            "memory",
            "logs",
            "open3d_threads",
            "shared_data",
            "paper_numbers",
            "layers",
        ),
        "foundations: errors, array and memory helpers, thread and data-location policy, the papers' numbers",
    ),
    Layer(
        ("geometry", "classes", "metrics", "job_environment"),
        "camera geometry, class sets, label metrics; the environment every workflow job starts in",
    ),
    Layer(("bootstrap",), "intervals over per-frame metrics"),
    Layer(("io",), "every file format: the frame store, images, trajectories, tables, propagated labels"),
    Layer(
        ("config", "reporting", "split"),
        "the config schema; the text tooling of pages and docs blocks; keyframe splits",
    ),
    Layer(("labelme", "crf"), "LabelMe files; CRF inference on pixels and on points"),
    Layer(("datasets",), "readers of real datasets, the synthetic world, ingest, annotation"),
    Layer(
        ("poses", "superpixels", "segmentation", "propagation"),
        "paper 1's stages (poses, superpixels, propagation) and paper 2's segments",
    ),
    Layer(("semantics", "calibration", "nets"), "segment classifiers, confidence calibration, SegNet"),
    Layer(("mapping",), "paper 2's labelled voxel maps"),
    Layer(("suggest", "realism", "evaluation"), "frames to annotate next, sensor realism, the papers' tables"),
    Layer(("studies", "viewer"), "experiments built on the tables; the review page"),
    Layer(("figures",), "every figure"),
    Layer(("cli",), "the `labelprop` command"),
)
LAYERS: tuple[tuple[str, ...], ...] = tuple(layer.names for layer in LAYER_LIST)


def layer_of(module: str) -> int:
    """The layer of a dotted module name inside labelprop ('labelprop.io.images' -> 3)."""
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else ""
    for index, names in enumerate(LAYERS):
        if top in names:
            return index
    raise KeyError(f"{module}: its top-level name {top!r} is in no layer of labelprop.layers.LAYERS")
