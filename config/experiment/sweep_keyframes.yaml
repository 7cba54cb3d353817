# @package _global_
# A sweep of the split ratio (split.ratio's kind: fraction of each sequence's annotated keyframes
# that propagate; the rest evaluate) on the development split (experiment=dev, results_dev/): one
# split and one propagation run per ratio and Table II method, tables/sweep_split_ratio.{csv,md,html}
# and figures/sweeps/split_ratio.png. Never on the default experiment's scenes, the test set.
#   snakemake -j2 results_dev/tables/sweep_split_ratio.csv --config 'overrides=["experiment=sweep_keyframes"]'
defaults:
  - dev
  - _self_

experiment:
  name: sweep_keyframes
  sweeps:
    split_ratio: [0.25, 0.375, 0.5, 0.625, 0.75]
