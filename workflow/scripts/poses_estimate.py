"""Rule poses_estimate: a sequence's trajectory by visual odometry, plus its per-frame status file."""

import cv2

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.poses import estimate_store, write_result

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    result = estimate_store(store, snakemake.wildcards.method, snakemake.params.poses)
    write_result(result, snakemake.output.poses, snakemake.output.status)
