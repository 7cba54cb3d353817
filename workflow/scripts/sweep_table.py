"""Rule sweep_table: evaluate every sweep point on its own keyframe split, summarise per value."""

from labelprop.classes import ClassSet
from labelprop.evaluation.table2 import evaluate_run, propagation_table
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.split import read_split
from labelprop.studies.sweeps import defaults_text, sweep_summary

parameter = snakemake.wildcards.parameter
with log_to(snakemake.log[0]) as log:
    classes = ClassSet.from_dict(snakemake.params.classes)
    stores = {s: FrameStore(p) for s, p in zip(snakemake.params.sequences, snakemake.input.stores)}
    records, values = [], {}
    for run, path, split_path in zip(snakemake.params.runs, snakemake.input.runs, snakemake.input.splits):
        store = stores[run["sequence"]]
        split = read_split(split_path)
        confusions = evaluate_run(
            store, PropagatedLabels(path, store.size), split, len(classes), snakemake.params.frame_every
        )
        values[(run["method"], run["variant"])] = run["value"]
        for protocol, confusion in confusions.items():
            records.append({**run, "protocol": protocol, "confusion": confusion})
        log.info("%s %s %s = %g evaluated", run["sequence"], run["method"], parameter, run["value"])
    default = snakemake.params.default
    summary = sweep_summary(propagation_table(records, classes.names), values, parameter, default)
    notes = (
        f"Mean over the sequences {', '.join(snakemake.params.sequences)} of each run's scores (%), against "
        f"{snakemake.params.label}. protocol keyframes: evaluation keyframes of the run's own split; dense: every "
        "propagation.frame_every-th frame and the evaluation keyframes against the dense ground truth "
        "(synthetic data). Variants name every swept value. gain: mean IoU over the default's run "
        f"({defaults_text(default, parameter)}) of the same method and protocol, paired by sequence, with its 95 % t "
        "interval and the paired t-test's p; p_holm and verdict_holm: Holm's correction over the other values "
        "of that method and protocol (claim: the value beats the default)."
    )
    write_table(
        summary,
        snakemake.output.csv,
        snakemake.output.md,
        title=f"Propagation sweep over the {snakemake.params.label}",
        notes=notes,
    )
