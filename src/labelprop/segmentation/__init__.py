"""Temporally consistent segmentation (paper 2, section 3), the StreamGBH baseline and the
supervoxel metrics of Table 1.

The package itself imports nothing: import each name from its module.
"""
