"""Rule calibration_table: ECE per method on the evaluation frames, raw and calibrated (fit on the
held-out propagation keyframes), the calibration maps, and the reliability diagram."""

import numpy as np

from labelprop.calibration.counts import run_counts
from labelprop.calibration.records import read_holdout
from labelprop.calibration.table import MethodCounts, calibration_table, maps_table
from labelprop.figures.calibration import reliability_figure
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.split import read_split

NOTES = """Confidence = the propagated confidence maps (confidence/<id>.png, the share F of the chosen label). fit: each
method's labels of the propagation keyframes, every keyframe propagated from the other propagation keyframes
(leave one out; interior keyframes only where a sequence has them; labelprop.calibration.holdout), pooled over the
sequences; evaluation frames (the split's held-out keyframes and evaluation-only frames) are never fitted on.
Calibration: isotonic regression of right/wrong on the confidence level (maps in confidence_calibration_maps.csv).
accuracy, confidence_* and ece_* are on the evaluation frames against their annotations, in %: ECE = expected
calibration error over 10 equal confidence bins, weighted by pixels (0 = calibrated); _before = raw confidence,
_after = calibrated. fit_ece_before = raw ECE on the held-out keyframes. Pixels of class 0 in the annotation are
left out; a pixel left at 0 counts as wrong. Not calibrated: optical_flow (holding out a keyframe costs its whole
run again) and superpixel_oracle (a ceiling that reads the ground truth)."""

with log_to(snakemake.log[0]):
    sequences = snakemake.params.sequences
    stores = {s: FrameStore(p) for s, p in zip(sequences, snakemake.input.stores)}
    splits = {s: read_split(p) for s, p in zip(sequences, snakemake.input.splits)}
    holdouts = read_holdout(snakemake.input.holdout)
    runs = dict(zip(((r["method"], r["sequence"]) for r in snakemake.params.runs), snakemake.input.runs))
    methods = []
    for method, variant in snakemake.params.methods.items():
        fit = sum((holdouts[s][method]["counts"] for s in sequences), np.zeros((256, 2), np.int64))
        evaluation = np.zeros((256, 2), np.int64)
        for s in sequences:
            evaluation += run_counts(
                stores[s], PropagatedLabels(runs[(method, s)], stores[s].size), splits[s]["evaluate"]
            )
        methods.append(
            MethodCounts(
                method,
                variant,
                fit,
                sum(len(holdouts[s][method]["keyframes"]) for s in sequences),
                evaluation,
                sum(len(splits[s]["evaluate"]) for s in sequences),
            )
        )
    write_table(
        calibration_table(methods),
        snakemake.output.table[0],
        snakemake.output.table[1],
        title="Calibration of the propagated confidence (expected calibration error, %)",
        notes=NOTES,
    )
    atomic_write_text(snakemake.output.maps, maps_table(methods).to_csv(index=False, float_format="%.6g"))
    reliability_figure(methods, snakemake.output.figure)
