# @package _global_
# The annotation budget curve (workflow/rules/annotation_budget.smk) on the default experiment's
# eight propagation sequences: accuracy against annotated keyframes per sequence, uniform
# spacing against `labelprop suggest`, scored on every 10th frame (1/3 s at 30 Hz). Its own
# results folder; no mapping scenes. Run only the curve:
#   snakemake -j2 annotation_budget --config 'overrides=["experiment=annotation_budget"]'
defaults:
  - paper
  - _self_

results: results_annotation_budget

experiment:
  name: annotation_budget
  mapping_sequences: []

propagation:
  score_every: 10
