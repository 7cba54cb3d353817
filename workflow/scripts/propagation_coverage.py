"""Rule propagation_coverage: what leaving the pixels without keyframe evidence unlabelled costs and
saves, per method and sequence, on the frames Table II scores (labelprop.evaluation.coverage)."""

from labelprop.evaluation.coverage import coverage_rows, coverage_table
from labelprop.evaluation.error_sources import breakdown_protocol
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.split import read_split

NOTES = """The labelled ground-truth pixels of the {protocol} protocol's frames, split by each method's evidence
mask (labelprop.propagation.evidence_mask: a keyframe label lands within evidence.reach_px, or covers the pixel's
superpixel to at least evidence.min_superpixel_share). coverage = the share with evidence (what a user gets labelled
under user_labels.unseen: unlabelled); kept accuracy = the accuracy of those; filled accuracy = the accuracy the stored,
filled labels have on the rest (what user_labels.unseen: fill gives); error ratio = (100 - filled) / (100 - kept): how
many times as often a filled pixel is wrong as a kept one (inf: no kept pixel is wrong; nan: nothing filled). mean =
coverage over the sequences, the accuracies over those with pixels both kept and filled, the ratio of those means.
Methods without an evidence mask (floors, oracle) have no row."""

with log_to(snakemake.log[0]):
    stores = {s: FrameStore(p) for s, p in zip(snakemake.params.sequences, snakemake.input.stores)}
    splits = {s: read_split(p) for s, p in zip(snakemake.params.sequences, snakemake.input.splits)}
    runs = {
        (run["method"], run["sequence"]): PropagatedLabels(path, stores[run["sequence"]].size)
        for run, path in zip(snakemake.params.runs, snakemake.input.runs)
    }
    protocol = breakdown_protocol(stores)
    methods = list(dict.fromkeys(run["method"] for run in snakemake.params.runs))
    rows = coverage_rows(stores, splits, runs, methods, snakemake.params.score_every, protocol)
    write_table(
        coverage_table(rows),
        snakemake.output[0],
        snakemake.output[1],
        title=f"Pixels without keyframe evidence: coverage and accuracy, kept against filled ({protocol} protocol)",
        notes=NOTES.format(protocol=protocol),
    )
