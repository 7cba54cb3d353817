"""Rule mapping_frames_table: the frames paper 2 maps and its estimated world frame, per scene."""

from labelprop.evaluation.mapping_frames import frames_table
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    reports = [read_json(path, "mapping-frames report", "mapping_frames") for path in snakemake.input.reports]
    write_table(
        frames_table(reports),
        snakemake.output[0],
        snakemake.output[1],
        title="Frames paper 2 maps, and its world frame (paper 2, sections 3.1 and 4)",
        notes="frames: frames of the video; mapped: frames segmented, classified and fused (selection motion: each at "
        "least mapping.frames.min_translation_m or min_rotation_deg from the last, on the estimated trajectory, plus "
        "the annotated keyframes; all: every frame). mean_translation_m / mean_rotation_deg: between consecutive "
        "mapped frames. With gravity estimate the trajectory starts at the origin and the up direction and floor "
        "come from the data; up_error_deg: angle between the estimated and the true up; height_error_cm: estimated "
        "minus true height of the first camera above the floor (synthetic scenes only: their world is z up, floor "
        "at 0).",
    )
