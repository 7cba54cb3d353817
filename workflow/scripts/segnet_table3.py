"""Rule table3: paper 1's Table III from every model's scores under both schedules, the paper's
numbers beside, the paired test of each claim, and the reading copied into the README."""

import json

import numpy as np

from labelprop.evaluation.table3 import (
    claim_tests,
    gain_over_gt,
    majority_floor,
    resolution_ceiling,
    runs_table,
    segnet_table,
)
from labelprop.evaluation.table3_reading import floor_note, reading_markdown
from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.images import read_label
from labelprop.logs import log_to
from labelprop.nets.class_weights import class_pixel_counts
from labelprop.nets.trainsets import TRAINSETS, trainset_from_json
from labelprop.tables import write_table

with log_to(snakemake.log[0]):
    manifest = json.loads(open(snakemake.input.trainsets).read())
    model_scores = {
        tuple(model): json.loads(open(path).read())
        for model, path in zip(snakemake.params.models, snakemake.input.scores)
    }
    runs = runs_table(snakemake.params.runs, model_scores)
    sizes = {}
    for slug in dict.fromkeys(r["trainset"] for r in snakemake.params.runs):
        samples = manifest["sets"][slug]
        sizes[TRAINSETS[slug]] = {
            "images": len(samples),
            "gt_images": sum(s["source"] == "gt" for s in samples),
            "prop_images": sum(s["source"] == "prop" for s in samples),
        }
    n_classes = len(snakemake.params.classes["classes"])
    gt_labels = (read_label(s.label) for s in trainset_from_json(manifest, "gt", snakemake.input.trainsets))
    train_counts, _ = class_pixel_counts(gt_labels, n_classes)
    test_truth = np.asarray(next(iter(model_scores.values()))["confusion"]).sum(axis=1)
    p = snakemake.params.segnet
    test_annotations = (
        store.label(k) for store in map(FrameStore, snakemake.input.test_stores) for k in store.keyframes
    )
    ceiling = resolution_ceiling(test_annotations, (p["width"], p["height"]), n_classes)
    table = segnet_table(runs, sizes, majority_floor(train_counts, test_truth), ceiling)
    tests = claim_tests(runs)
    keyframes = next(iter(model_scores.values()))["keyframes"]
    seeds = sorted({int(s) for s in p["seeds"]})
    notes = [
        f"Global, average per-class and mean IoU accuracy (%) on all {keyframes} annotated keyframes of the test "
        f"sequences ({', '.join(snakemake.params.test_sequences)}); class 0 (unknown) ignored. paper_*: paper 1's Table III (SUN3D); "
        "images_per_gt: the set's size over GT's.",
        f"segnet={p['name']}: widths {p['widths']}, convs {p['convs']}, {p['width']}x{p['height']}, {p['optimizer']} lr {p['lr']:g} "
        f"({p['lr_schedule']} schedule), batch {p['batch_size']}, median-frequency balancing per training set, trained from scratch; "
        f"mean over seeds {seeds} (the same for every set), *_std = their sample standard deviation. iterations: paper 1's schedule "
        f"(the Prop-large sets train {p['iterations_large']} instead of {p['iterations_small']}, as 50k against 40k); equal_*: every set "
        f"trains {p.get('equal_iterations')} iterations.",
        floor_note(table),
        "Claims of paper 1, tested seed against seed: propagation_table3_tests.csv.",
    ]
    if {"GT", "GT+Prop-large"} <= set(table.train_set):
        gain = gain_over_gt(table, runs)
        seed_by_seed = "; ".join(
            f"{label} {gain[f'wins_{m}']} of {len(gain[f'paired_{m}'])} ({', '.join(f'{v:+.1f}' for v in gain[f'paired_{m}'])})"
            for m, label in (("global", "global"), ("per_class", "per-class"), ("iou", "IoU"))
        )
        notes.append(
            f"GT+Prop-large - GT (paper's schedule): global {gain['global']:+.1f}, per-class {gain['per_class']:+.1f}, IoU {gain['iou']:+.1f} points "
            f"(paper: {gain['paper_global']:+.1f}, {gain['paper_per_class']:+.1f}, {gain['paper_iou']:+.1f}). "
            f"Seeds GT+Prop-large wins, same seed against same seed: {seed_by_seed}."
        )
    write_table(
        table,
        snakemake.output[0],
        snakemake.output[1],
        title="Table III: SegNet trained on propagated labels (paper 1)",
        notes="\n\n".join(n for n in notes if n),
    )
    atomic_write_text(snakemake.output.runs, runs.to_csv(index=False, float_format="%.2f"))
    atomic_write_text(snakemake.output.tests, tests.to_csv(index=False, float_format="%.4g"))
    atomic_write_text(snakemake.output.reading, reading_markdown(table, tests, p))
