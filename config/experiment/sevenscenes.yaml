# @package _global_
# 7-Scenes redkitchen with its ground-truth poses (no labels, so no keyframes):
#   snakemake -j2 all --config 'overrides=["dataset=sevenscenes","experiment=sevenscenes","dataset.root=/data/7scenes"]'
# `frames` is a frame limit (null: all 1000).
experiment:
  name: sevenscenes
  propagation_sequences:
    - {name: redkitchen, role: train, frames: 30, labelled: false}
