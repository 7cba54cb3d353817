"""Rules propagation_table2 / propagation_sweep: paper 1's Table II from propagated labels, both protocols,
with intervals and (propagation_table2) the family of claims, tested with Holm's correction."""

from labelprop.classes import ClassSet
from labelprop.evaluation.error_sources import UNSEEN_PX, breakdown_protocol, error_table, sequence_error_rows
from labelprop.evaluation.table2 import (
    dense_protocol_note,
    difference_notes,
    evaluate_frames,
    paired_differences,
    propagation_table,
    run_energy,
)
from labelprop.evaluation.table2_reading import family_line, reading_markdown
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.poses.error_table import trajectory_error_note
from labelprop.split import read_split

NOTES = """protocol keyframes = the paper's (evaluation frames against their annotations: the held-out keyframes and the
annotated frames between keyframes that only evaluate); dense = every propagation.score_every-th frame and every
evaluation frame, the same frames for every method, against the dense ground truth (synthetic data). Class 0
(unknown) is ignored in the ground truth; a pixel a method leaves at 0 counts as wrong; means average over the
classes present. *_ci_low / *_ci_high: 95 % interval. A sequence's row: a seeded bootstrap (2000 resamples) of its
frames, on the dense protocol in blocks of {block} consecutive scored frames (propagation.interval_block, a circular
block bootstrap, as neighbouring frames are alike; at most half the frames a block), on the keyframes protocol frame by
frame (the evaluation frames are far apart). The mean row: the t interval over the sequences (with one sequence, that
sequence's interval). role: floors copy a keyframe's annotation; superpixel_oracle gives every superpixel its true
majority class, it reads the ground truth and is a ceiling, not a method. energy: mean per-pixel energy of paper 1's
eq. 1 of the run's own labelling (projection_paper: no occlusion test, so its own unary). paper_* = paper 1's Table II
mean row (SUN3D), beside projection_paper (paper 1's method as written) and optical_flow.
Variant: poses_<trajectory>-sp_<superpixels>-potts<b>-occ_<depth|zbuffer|none>; optical_flow (paper 1's OF
baseline): flow_<dis|farneback>-sp_<superpixels>-potts<b>."""

DIFFERENCES_NOTE = """Differences of the mean rows in points, paired t-test over the sequences (with one sequence,
the paired bootstrap of its frames): 95 % interval, p before and after Holm's correction, the detectable gain, the
reading after the correction (tables/propagation_table2_differences.csv has every sequence, paired over frames):"""

ERROR_METHODS = ("projection_paper", "projection", "projection_refined", "projection_every_keyframe")
ERROR_NOTES = """Each wrong pixel of the {protocol} protocol's frames gets the first cause that applies (labelprop.evaluation.error_sources):
unseen = no label of the frame's two nearest keyframes projects within {unseen_px} px; superpixel boundary = the superpixel oracle is wrong there too;
pose / projection = the keyframes' own votes at the pixel name a wrong class; CRF = the rest (votes right or absent,
oracle right, the decode chose wrong). error = all wrong pixels; the causes add up to it."""  # noqa: E501 (as printed)
ERROR_KEYFRAMES_NOTE = """
No dense ground truth (the data annotates keyframes only): the frames are the evaluation frames, the truth their
annotations, and the oracle takes its classes from the same annotations."""

POSES = {
    "gt": "the frame store's ground-truth trajectory (for synthetic data: the renderer's exact poses)",
    "odometry": "visual odometry estimated from the frames themselves (paper 2, section 3.1), as a user without "
    "ground truth gets them",
    "rgbd_odometry": "Open3D's RGB-D odometry estimated from the frames themselves",
}

with log_to(snakemake.log[0]):
    classes = ClassSet.from_dict(snakemake.params.classes)
    stores = {s: FrameStore(p) for s, p in zip(snakemake.params.sequences, snakemake.input.stores)}
    splits = {s: read_split(p) for s, p in zip(snakemake.params.sequences, snakemake.input.splits)}
    records, runs = [], {}
    for run, path in zip(snakemake.params.runs, snakemake.input.runs):
        store = stores[run["sequence"]]
        propagated = PropagatedLabels(path, store.size)
        runs[(run["method"], run["sequence"])] = propagated
        scored = evaluate_frames(store, propagated, splits[run["sequence"]], len(classes), snakemake.params.score_every)
        for protocol, frames in scored.items():
            records.append(
                {
                    **run,
                    "protocol": protocol,
                    "confusions": frames["confusions"],
                    "energy": run_energy(propagated, frames["frames"]),
                }
            )
    block = snakemake.params.interval_block
    table = propagation_table(records, classes.names, block)
    poses = snakemake.params.get("poses")
    notes = NOTES.format(block=block)
    if poses is not None:
        notes += f"\nPoses used to propagate: {poses} = {POSES.get(poses, poses)}."
        error = trajectory_error_note(poses, snakemake.input.get("pose_errors", []))
        if error:
            notes += f" {error}"
    absent = dense_protocol_note(stores)
    if absent:
        notes += "\n" + absent
    differences, errors = None, None
    if "differences" in snakemake.output.keys():
        differences = paired_differences(records, block=block)
        atomic_write_text(snakemake.output.differences, differences.to_csv(index=False, float_format="%.4g"))
        notes += f"\n\n{family_line(differences)}\n{DIFFERENCES_NOTE}\n{difference_notes(differences)}"
    write_table(table, snakemake.output[0], snakemake.output[1], title=snakemake.params.title, notes=notes)
    protocol = breakdown_protocol(stores)
    if "errors" in snakemake.output.keys():
        rows = sequence_error_rows(stores, splits, runs, ERROR_METHODS, snakemake.params.score_every, protocol)
        errors = error_table(rows)
        write_table(
            errors,
            snakemake.output.errors[0],
            snakemake.output.errors[1],
            title=f"Where Table II's remaining error comes from ({protocol} protocol, % of labelled pixels)",
            notes=ERROR_NOTES.format(protocol=protocol, unseen_px=UNSEEN_PX)
            + ("" if protocol == "dense" else ERROR_KEYFRAMES_NOTE),
        )
    if "reading" in snakemake.output.keys():
        atomic_write_text(
            snakemake.output.reading, reading_markdown(table, differences, errors, protocol, absent, block)
        )
