# Superpixels (paper 1, III-A). planes = graph-based segments whose boundaries are augmented with
# the boundaries of dominant, Manhattan-aligned planes found by RANSAC on the depth (MCG stand-in).
# Other methods: slic, felzenszwalb (superpixels.method). Every key and its default:
# labelprop.config.superpixels.SuperpixelsConfig (docs/config.md); this option changes none of them.
