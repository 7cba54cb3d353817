# @package _global_
# Paper 1's Table III claim "GT+Prop-large beats GT" (+5.3 mean IoU, +5.7 global in the paper)
# with the power to decide it, every model trained to convergence: the default run's five seeds
# measured a gain sd of about 2.8 points of IoU and 3.9 of global, too wide to see +5 after the
# correction (detectable 9.7 IoU). Here 16 seeds of the two sets alone (a family of 3 tests, one
# claim x 3 metrics), and 16 annotated frames per test sequence instead of 8.
# Each model trains until its mean IoU on two validation sequences (development scenes, seeds
# 1005 and 1007, never trained on or scored in a table) has not improved for 6 checks of every
# 50 iterations, at most 2000, and keeps its best check's weights (segnet.stopping).
# The same train and test sequences as the default experiment. Its own results folder, Table III
# only; make reproduce-table3-power (about 27 min on 2 cores), and make docs sets its verdict
# beside the default run's on the front page:
#   snakemake -j2 all --config 'overrides=["experiment=table3_power"]'
defaults:
  - paper
  - _self_

results: results_table3_power

experiment:
  name: table3_power
  table3_only: true
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 69, keyframes: 4, seed: 1, evaluation_frames: 4}
    - {name: hv-c5, role: train, frames: 259, keyframes: 4, seed: 2, evaluation_frames: 4}
    - {name: studyroom, role: train, frames: 204, keyframes: 4, seed: 3, evaluation_frames: 4}
    - {name: mit-32, role: train, frames: 151, keyframes: 4, seed: 4, evaluation_frames: 4}
    - {name: dorm, role: test, frames: 144, keyframes: 4, seed: 5, evaluation_frames: 12}
    - {name: hv-c6, role: test, frames: 116, keyframes: 4, seed: 6, evaluation_frames: 12}
    - {name: hv-c8, role: test, frames: 132, keyframes: 4, seed: 7, evaluation_frames: 12}
    - {name: mit-lab, role: test, frames: 441, keyframes: 4, seed: 8, evaluation_frames: 12}
    - {name: val-dorm, role: validation, frames: 144, keyframes: 4, seed: 1005, evaluation_frames: 4}
    - {name: val-hv-c8, role: validation, frames: 132, keyframes: 4, seed: 1007, evaluation_frames: 4}
  mapping_sequences: []
  classifier_rooms: []

segnet:
  schedule:
    trainsets: [gt, gt+prop-large]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
    equal_iterations: null
  stopping:
    validate_every: 50
    criterion: iou
    patience: 6
    max_iterations: 2000
