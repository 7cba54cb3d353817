"""Rule propagate_superpixel_oracle: Table II's ceiling (labelprop.propagation.oracle) of one sequence."""

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import read_superpixels
from labelprop.logs import log_to
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.oracle import propagate_oracle
from labelprop.split import read_split

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    targets = scored_frames(store.frame_ids, split["propagate"], split["evaluate"], snakemake.params.score_every)
    propagate_oracle(
        store,
        read_superpixels(snakemake.input.superpixels, store.size),
        len(classes),
        classes.palette,
        snakemake.output[0],
        targets,
        info={"variant": f"sp_{snakemake.wildcards.superpixels}", "classes": classes.name},
    )
