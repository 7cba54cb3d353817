"""Superpixels: the regions over which paper 1 pools projected label evidence (III-A).

Methods: `slic`, `felzenszwalb` (colour only) and `planes` (graph-based segments whose
boundaries are augmented with dominant-plane boundaries from depth; our MCG stand-in).

The package itself imports nothing, so reading a superpixel file does not load Open3D's
plane fit: import each name from its module (`compute.compute_superpixels`).
"""
