"""Rule segmentation_figure: paper 2's Fig. 3 for one sequence."""

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.figures.segmentation import segmentation_figure
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation.segment_files import read_segments

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    settings = structured(SegmentationConfig, snakemake.params.segmentation, "segmentation")
    methods = {
        "StreamGBH": read_segments(snakemake.input.streamgbh),
        "ours (consistent)": read_segments(snakemake.input.consistent),
    }
    segmentation_figure(store, methods, settings.figure_frames, snakemake.output[0])
