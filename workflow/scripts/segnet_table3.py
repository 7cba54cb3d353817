"""Rule table3: paper 1's Table III from every model's scores, the paper's numbers beside."""

import json

from labelprop.evaluation.table3 import gain_over_gt, runs_table, segnet_table
from labelprop.io import atomic_write_text
from labelprop.logs import log_to
from labelprop.nets.experiment import iterations_for
from labelprop.tables import write_table

with log_to(snakemake.log[0]):
    manifest = json.loads(open(snakemake.input.trainsets).read())
    scores = {(trainset, int(seed)): json.loads(open(path).read()) for (trainset, seed), path in zip(snakemake.params.runs, snakemake.input.scores)}
    rows = []
    for trainset in dict.fromkeys(t for t, _ in snakemake.params.runs):
        samples = manifest["sets"][trainset]
        rows.append({
            "trainset": trainset,
            "images": len(samples),
            "gt_images": sum(s["source"] == "gt" for s in samples),
            "prop_images": sum(s["source"] == "prop" for s in samples),
            "iterations": iterations_for(trainset, snakemake.params.segnet),
            "runs": [{"seed": seed, **{m: score[m] for m in ("global", "per_class", "iou")}} for (t, seed), score in scores.items() if t == trainset],
        })
    table, runs = segnet_table(rows), runs_table(rows)
    p = snakemake.params.segnet
    keyframes = next(iter(scores.values()))["keyframes"]
    seeds = sorted({seed for _, seed in scores})
    notes = [
        f"Global, average per-class and mean IoU accuracy (%) on all {keyframes} annotated keyframes of the test "
        f"sequences ({', '.join(snakemake.params.test_sequences)}); class 0 (unknown) ignored. paper_*: paper 1's Table III (SUN3D).",
        f"segnet={p['name']}: widths {p['widths']}, convs {p['convs']}, {p['width']}x{p['height']}, {p['optimizer']} lr {p['lr']:g} "
        f"({p['lr_schedule']} schedule), batch {p['batch_size']}, median-frequency balancing per training set, trained from scratch; "
        f"mean over seeds {seeds}, *_std = their sample standard deviation.",
    ]
    if {"GT", "GT+Prop-large"} <= set(table.train_set):
        gain = gain_over_gt(table, runs)
        seed_by_seed = "; ".join(
            f"{label} {gain[f'wins_{m}']} of {len(gain[f'paired_{m}'])} ({', '.join(f'{v:+.1f}' for v in gain[f'paired_{m}'])})"
            for m, label in (("global", "global"), ("per_class", "per-class"), ("iou", "IoU")))
        notes.append(
            f"GT+Prop-large - GT: global {gain['global']:+.1f}, per-class {gain['per_class']:+.1f}, IoU {gain['iou']:+.1f} points "
            f"(paper: {gain['paper_global']:+.1f}, {gain['paper_per_class']:+.1f}, {gain['paper_iou']:+.1f}). "
            f"Seeds GT+Prop-large wins, same seed against same seed: {seed_by_seed}."
        )
    write_table(table, snakemake.output[0], snakemake.output[1], title="Table III: SegNet trained on propagated labels (paper 1)", notes="\n\n".join(notes))
    atomic_write_text(snakemake.output.runs, runs.to_csv(index=False, float_format="%.2f"))
