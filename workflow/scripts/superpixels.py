"""Rule superpixels: every frame of one sequence, one method, into superpixels.npz."""

import cv2

from labelprop.config.structured import structured
from labelprop.config.superpixels import SuperpixelsConfig
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.superpixels.segment_sequence import segment_sequence

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    settings = structured(SuperpixelsConfig, snakemake.params.superpixels, "superpixels")
    segment_sequence(FrameStore(snakemake.input.store), settings, snakemake.output[0])
