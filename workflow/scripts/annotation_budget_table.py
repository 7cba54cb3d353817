"""Rule annotation_budget: the curve's table (with uniform spacing's need at each suggested point) and figure."""

from labelprop.classes import ClassSet
from labelprop.figures.sweep import sweep_figure
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.propagation.table2_runs import OURS
from labelprop.studies.annotation_budget_files import read_points
from labelprop.studies.annotation_budget_table import GOAL_SAVED, PARAMETER, budget_records, budget_table, reading

NOTES = """Mean over the sequences (%), 95 % t interval over them, of ours' propagated labels ({method}, its
default variant) from each point's keyframes, scored as Table II's dense protocol: every propagation.score_every-th frame of
each sequence that is not one of the point's keyframes, against the dense ground truth (a sequence whose keyframes
take every scored frame has no point at that budget). keyframes = annotated keyframes per sequence (keyframes_used: the mean actually chosen; suggest stops early
where nothing more is worth annotating). uniform: evenly spaced, each in the middle of its share of the sequence;
suggested: the first n frames `labelprop suggest` picks from nothing annotated (3D coverage under the two nearest
keyframes). Keyframes are annotated from the ground truth in the dataset.annotation style. uniform_keyframes_same_iou:
keyframes uniform spacing needs for the suggested point's mean IoU, interpolated on its curve (blank outside it);
keyframes_saved_percent = 1 - keyframes_used / that. Goal: at least {goal:.0f} % saved.

{reading}"""  # noqa: E501 (the note's lines as the table prints them)

with log_to(snakemake.log[0]):
    classes = ClassSet.from_dict(snakemake.params.classes)
    points = {
        (r["sequence"], r["strategy"]): read_points(p) for r, p in zip(snakemake.params.runs, snakemake.input.points)
    }
    summary = budget_table(budget_records(points), classes.names)
    write_table(
        summary,
        snakemake.output.table[0],
        snakemake.output.table[1],
        title="Annotation budget: accuracy against annotated keyframes, uniform spacing against suggested",
        notes=NOTES.format(method=OURS, goal=GOAL_SAVED, reading=reading(summary)),
    )
    curve = summary.rename(columns={"strategy": "method"}).assign(protocol="dense")
    sweep_figure(curve, PARAMETER, "annotated keyframes per sequence", snakemake.output.figure)
