# @package _global_
# The default (paper) experiment plus paper 2's Table 3 taken apart (workflow/rules/mapping_ablation.smk):
# segments x scores x fusion on every mapping scene, tables/mapping_table3_ablation.{csv,md}, its
# claim tests and reading, and Table 1 over StreamGBH's hierarchy levels (experiment.level_curve).
# It shares the default run's results/ folder and cache, so after
# `make reproduce` only the ablation's own jobs run:
#   snakemake -j2 all --config 'overrides=["experiment=mapping_ablation"]'
defaults:
  - paper
  - _self_

experiment:
  name: mapping_ablation
  mapping_ablation: true
  level_curve: true
