# Superpixels (paper 1, III-A). planes = graph-based segments whose boundaries are augmented with
# the boundaries of dominant, Manhattan-aligned planes found by RANSAC on the depth (MCG stand-in).
# Other methods: slic, felzenszwalb. Every key: labelprop.config.superpixels.
method: planes
work_scale: 0.5
seed: 0
