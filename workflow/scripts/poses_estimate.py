"""Rule poses_estimate: a sequence's trajectory by visual odometry, plus its per-frame status file."""

import cv2

from labelprop.config.poses import OdometryConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.poses.estimate import estimate_store, write_result

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    settings = structured(OdometryConfig, snakemake.params.odometry, "odometry")
    result = estimate_store(store, snakemake.wildcards.method, settings)
    write_result(result, snakemake.output.poses, snakemake.output.status)
