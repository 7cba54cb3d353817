# @package _global_
# The default (paper) experiment plus a sweep of the Potts weight b of the propagation CRF:
# one run per value and method (ours and optical flow), tables/sweep_potts.{csv,md,html} and
# figures/sweeps/potts.png (global / mean IoU against b). Values already built stay cached.
#   snakemake -j2 all --config 'overrides=["experiment=sweep_potts"]'
defaults:
  - paper
  - _self_

experiment:
  name: sweep_potts
  sweeps:
    potts: [0.0, 0.5, 1.0, 2.5, 5.0, 10.0]
