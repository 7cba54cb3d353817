"""Rule table3: paper 1's Table III from the five models' scores, the paper's numbers beside."""

import json

from labelprop.evaluation.table3 import gain_over_gt, segnet_table
from labelprop.logs import log_to
from labelprop.nets.experiment import iterations_for
from labelprop.tables import write_table

with log_to(snakemake.log[0]):
    manifest = json.loads(open(snakemake.input.trainsets).read())
    rows = []
    for trainset, path in zip(snakemake.params.trainsets, snakemake.input.scores):
        score = json.loads(open(path).read())
        samples = manifest["sets"][trainset]
        rows.append({
            "trainset": trainset,
            "images": len(samples),
            "gt_images": sum(s["source"] == "gt" for s in samples),
            "prop_images": sum(s["source"] == "prop" for s in samples),
            "iterations": iterations_for(trainset, snakemake.params.segnet),
            "global": score["global"], "per_class": score["per_class"], "iou": score["iou"],
            "keyframes": score["keyframes"],
        })
    table = segnet_table(rows)
    p = snakemake.params.segnet
    notes = [
        f"Global, average per-class and mean IoU accuracy (%) on all {rows[0]['keyframes']} annotated keyframes of the test "
        f"sequences ({', '.join(snakemake.params.test_sequences)}); class 0 (unknown) ignored. paper_*: paper 1's Table III (SUN3D).",
        f"segnet={p['name']}: widths {p['widths']}, convs {p['convs']}, {p['width']}x{p['height']}, {p['optimizer']} lr {p['lr']:g}, "
        f"batch {p['batch_size']}, median-frequency balancing per training set, trained from scratch.",
    ]
    if {"gt", "gt+prop-large"} <= set(snakemake.params.trainsets):
        gain = gain_over_gt(table)
        notes.append(
            f"GT+Prop-large - GT: global {gain['global']:+.1f}, per-class {gain['per_class']:+.1f}, IoU {gain['iou']:+.1f} points "
            f"(paper: {gain['paper_global']:+.1f}, {gain['paper_per_class']:+.1f}, {gain['paper_iou']:+.1f})."
        )
    write_table(table, snakemake.output[0], snakemake.output[1], title="Table III: SegNet trained on propagated labels (paper 1)", notes="\n\n".join(notes))
