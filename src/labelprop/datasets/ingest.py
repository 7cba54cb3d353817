"""One entry point that ingests a sequence of any configured dataset into the frame store."""

from __future__ import annotations

from pathlib import Path

from labelprop.classes import ClassSet


def ingest_sequence(dataset: dict, spec: dict, class_set: dict, out_dir: str | Path, progress: bool = True) -> None:
    """Write the frame store of sequence `spec` of `dataset` (config dicts) to `out_dir`."""
    classes = ClassSet.from_dict(class_set)
    name = dataset["name"]
    if name == "synthetic":
        from labelprop.datasets.generate import write_synthetic_sequence

        write_synthetic_sequence(out_dir, spec, dataset, classes, progress=progress)
    else:
        raise ValueError(f"dataset.name={name!r} is not a known dataset (synthetic)")
