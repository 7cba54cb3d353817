# @package _global_
# The default (paper) experiment plus a sweep of the split ratio (split.ratio's kind: fraction of
# each sequence's annotated keyframes that propagate; the rest evaluate): one split and one
# propagation run per ratio and method (ours and optical flow),
# tables/sweep_split_ratio.{csv,md,html}, figures/sweeps/split_ratio.png.
#   snakemake -j2 all --config 'overrides=["experiment=sweep_keyframes"]'
defaults:
  - paper
  - _self_

experiment:
  name: sweep_keyframes
  sweeps:
    split_ratio: [0.25, 0.375, 0.5, 0.625, 0.75]
