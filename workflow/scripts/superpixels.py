"""Rule superpixels: every frame of one sequence, one method, into superpixels.npz."""

import cv2

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.superpixels.run import segment_sequence

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    segment_sequence(FrameStore(snakemake.input.store), snakemake.params.superpixels, snakemake.output[0])
