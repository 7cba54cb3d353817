# @package _global_
# Paper 2's tables on ground-truth poses in the synthetic world's own frame (z up, floor at 0):
# what the default's odometry and estimated gravity cost. The same scenes and keyframe rule as
# the default, chosen on the true trajectory. Its own results folder, no propagation sequences;
# labelprop.studies.mapping_comparison sets it beside the default:
#   snakemake -j2 all --config 'overrides=["experiment=mapping_gt_poses"]'
defaults:
  - paper
  - override /poses: gt
  - _self_

results: results_mapping_gt_poses

experiment:
  name: mapping_gt_poses
  propagation_sequences: []

mapping:
  frames:
    gravity: world
