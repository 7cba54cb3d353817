"""Rule robustness_table: evaluate every robustness run once (Table II's two protocols), then
one row per axis point and protocol with its interval over sequences (labelprop.studies.robustness)."""

from labelprop.classes import ClassSet
from labelprop.evaluation.table2 import evaluate_frames
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.split import read_split
from labelprop.studies.robustness import keyframe_spacing_s, robustness_table

NOTES = """Mean over the sequences {sequences} of each run's Table II scores (%), with a 95 % t interval over the
sequences (*_ci_low / *_ci_high; with one sequence, a bootstrap of its frames). protocol keyframes: the evaluation frames
of the run's own split against their annotations; dense: every propagation.score_every-th frame and every evaluation frame
against the dense ground truth (synthetic data). Axes (docs/robustness.md): pose translation = every camera pose the run
reads (keyframes and targets) moved exactly value cm in a random direction; pose rotation = turned exactly value degrees
about a random axis through the camera centre (noise seeded by sequence and frame, labelprop.propagation.perturb);
misregistration = every depth map shifted value pixels to the right of colour; keyframe spacing = the keyframe split of
ratio `setting`, value = its mean seconds between propagation keyframes. Value 0 (and the default ratio) is the method's
default run. reference = True: optical flow reads neither poses nor depth, so on that axis it is its single default run
(no value; a flat line in the figure)."""  # noqa: E501 (the note's lines as the table prints them)

with log_to(snakemake.log[0]) as log:
    classes = ClassSet.from_dict(snakemake.params.classes)
    stores = {s: FrameStore(p) for s, p in zip(snakemake.params.sequences, snakemake.input.stores)}
    records = []
    for run, path, split_path in zip(snakemake.params.runs, snakemake.input.runs, snakemake.input.splits):
        store = stores[run["sequence"]]
        scored = evaluate_frames(
            store,
            PropagatedLabels(path, store.size),
            read_split(split_path),
            len(classes),
            snakemake.params.score_every,
        )
        for protocol, frames in scored.items():
            records.append({**run, "protocol": protocol, "confusions": frames["confusions"]})
        log.info("%s %s %s evaluated", run["sequence"], run["method"], run["variant"])
    per_ratio = {}
    for job, split_path in zip(snakemake.params.spacing, snakemake.input.spacing_splits):
        store = stores[job["sequence"]]
        per_ratio.setdefault(job["setting"], []).append(
            keyframe_spacing_s([store.timestamp(f) for f in read_split(split_path)["propagate"]])
        )
    spacing = {ratio: sum(values) / len(values) for ratio, values in per_ratio.items()}
    table = robustness_table(records, snakemake.params.points, classes.names, spacing)
    write_table(
        table,
        snakemake.output.csv,
        snakemake.output.md,
        title="Propagation accuracy against pose noise, misregistration and keyframe spacing",
        notes=NOTES.format(sequences=", ".join(snakemake.params.sequences)),
    )
