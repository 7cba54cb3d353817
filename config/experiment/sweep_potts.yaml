# @package _global_
# A sweep of the Potts weight b of the propagation CRF on the development split (experiment=dev,
# results_dev/): one run per value and Table II method, tables/sweep_potts.{csv,md,html} and
# figures/sweeps/potts.png (global / mean IoU against b). Settings are chosen on these scenes,
# never on the default experiment's, which are the test set. Values already built stay cached.
#   snakemake -j2 results_dev/tables/sweep_potts.csv --config 'overrides=["experiment=sweep_potts"]'
defaults:
  - dev
  - _self_

experiment:
  name: sweep_potts
  sweeps:
    potts: [0.0, 0.5, 1.0, 2.5, 5.0, 10.0]
