"""CRF inference, on pixels and on points.

- `potts` (with `contrast`): grid Potts models by alpha-expansion graph cuts (paper 1's decode).
- `dense_crf` (on the lattice of `permutohedral`): the fully connected CRF over a voxel map's
  points (paper 2's labelling), with pydensecrf as reference and fallback.

The package itself imports nothing: import each name from its module.
"""
