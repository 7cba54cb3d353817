# @package _global_
# Paper 2's tables in the consecutive-frame regime the project used before: the first 40 frames
# (1.3 s, 1-3 cm apart) of each mapping scene, every frame segmented, classified and fused. Its
# own results folder, no propagation sequences; labelprop.studies.mapping_comparison sets it beside the
# default (the paper's regime: 150 frames mapped at keyframes chosen by motion):
#   snakemake -j2 all --config 'overrides=["experiment=mapping_consecutive"]'
defaults:
  - paper
  - _self_

results: results_mapping_consecutive

experiment:
  name: mapping_consecutive
  propagation_sequences: []
  mapping_sequences:
    - {name: scene1, role: train, frames: 40, keyframes: 4, seed: 101}
    - {name: scene2, role: train, frames: 40, keyframes: 4, seed: 102}
    - {name: scene3, role: train, frames: 40, keyframes: 4, seed: 103}
    - {name: scene4, role: train, frames: 40, keyframes: 4, seed: 104}

mapping:
  frames:
    selection: all
