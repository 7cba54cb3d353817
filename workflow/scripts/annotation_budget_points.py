"""Rule annotation_budget_points: one sequence, one keyframe strategy, every budget of the curve."""

import cv2

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import read_superpixels
from labelprop.logs import log_to
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.frame_poses import poses_by_frame
from labelprop.studies.annotation_budget import budget_points
from labelprop.studies.annotation_budget_files import write_points

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    strategy = snakemake.wildcards.strategy
    points = budget_points(
        store,
        strategy,
        list(snakemake.params.budgets),
        poses_by_frame(snakemake.input.poses, store),
        read_superpixels(snakemake.input.superpixels, store.size),
        PropagationSettings.from_groups(snakemake.params.groups),
        classes.palette,
        snakemake.params.annotation,
        classes.names,
        snakemake.params.every,
        method=snakemake.params.method,
    )
    for point in points:
        log.info("%s %s %d: keyframes %s", store.name, strategy, point["budget"], " ".join(point["keyframes"]))
    write_points(snakemake.output[0], store.name, strategy, points)
