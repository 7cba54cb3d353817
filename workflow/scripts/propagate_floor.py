"""Rule propagate_floor: a Table II floor (labelprop.propagation.floors) of one sequence."""

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation.floors import propagate_floor
from labelprop.propagation.keyframes import scored_frames
from labelprop.split import read_split

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    targets = scored_frames(store.frame_ids, split["propagate"], split["evaluate"], snakemake.params.score_every)
    propagate_floor(
        store,
        split["propagate"],
        snakemake.wildcards.floor_method,
        classes.palette,
        snakemake.output[0],
        targets,
        info={"variant": snakemake.wildcards.variant, "classes": classes.name},
    )
