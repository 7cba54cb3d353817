# Temporally consistent segments (paper 2, section 3) and the StreamGBH baseline. Every key and
# its default: labelprop.config.segmentation.SegmentationConfig (docs/config.md); this option
# changes none of them.
