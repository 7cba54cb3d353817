"""Rule propagation_table3: paper 1's Table III from every model's scores under both schedules, the paper's
numbers beside, the paired test of each claim, and the reading docs/segnet.md shows."""

import numpy as np
import pandas as pd

from labelprop.config.segnet import SegnetConfig
from labelprop.config.structured import structured
from labelprop.evaluation.table3 import (
    claim_tests,
    majority_floor,
    resolution_ceiling,
    runs_table,
    segnet_table,
    stopped_at,
    table_notes,
    trainset_sizes,
)
from labelprop.evaluation.table3_reading import floor_note, reading_markdown
from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.artifacts import read_json
from labelprop.io.images import read_label
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.nets.class_weights import class_pixel_counts
from labelprop.nets.trainsets import trainset_from_json

with log_to(snakemake.log[0]):
    manifest = read_json(snakemake.input.trainsets, "training-set manifest", "segnet_trainsets")
    model_scores = {
        tuple(model): read_json(path, "model scores", "segnet_evaluate")
        for model, path in zip(snakemake.params.models, snakemake.input.scores)
    }
    stopped, best_checks = None, None
    if snakemake.params.converged:  # where each model trained to convergence stopped, by either criterion
        checks = [pd.read_csv(path) for path in snakemake.input.losses]
        criterion = snakemake.params.segnet["stopping"]["criterion"]
        stopped = {tuple(m): stopped_at(c, criterion) for m, c in zip(snakemake.params.models, checks)}
        best_checks = {k: int(np.median([stopped_at(c, k) for c in checks])) for k in ("loss", "iou")}
    runs = runs_table(snakemake.params.runs, model_scores, stopped)
    sizes = trainset_sizes(manifest, (r["trainset"] for r in snakemake.params.runs))
    n_classes = len(snakemake.params.classes["classes"])
    gt_labels = (read_label(s.label) for s in trainset_from_json(manifest, "gt", snakemake.input.trainsets))
    train_counts, _ = class_pixel_counts(gt_labels, n_classes)
    test_truth = np.asarray(next(iter(model_scores.values()))["confusion"]).sum(axis=1)
    segnet = structured(SegnetConfig, snakemake.params.segnet, "segnet")
    test_annotations = (
        store.label(k) for store in map(FrameStore, snakemake.input.test_stores) for k in store.keyframes
    )
    ceiling = resolution_ceiling(test_annotations, (segnet.network.width, segnet.network.height), n_classes)
    table = segnet_table(runs, sizes, majority_floor(train_counts, test_truth), ceiling)
    tests = claim_tests(runs)
    keyframes = next(iter(model_scores.values()))["keyframes"]
    notes = table_notes(
        table,
        runs,
        segnet,
        keyframes,
        list(snakemake.params.test_sequences),
        floor_note(table),
        list(snakemake.params.validation_sequences),
        best_checks,
    )
    write_table(
        table,
        snakemake.output[0],
        snakemake.output[1],
        title="Table III: SegNet trained on propagated labels (paper 1)",
        notes=notes,
    )
    atomic_write_text(snakemake.output.runs, runs.to_csv(index=False, float_format="%.2f"))
    atomic_write_text(snakemake.output.tests, tests.to_csv(index=False, float_format="%.4g"))
    atomic_write_text(snakemake.output.reading, reading_markdown(table, tests, segnet.schedule))
