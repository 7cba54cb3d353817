# @package _global_
# The development split: the default experiment's eight propagation sequences (the same recipes,
# lengths, keyframe spacing and poses) under other scene seeds (seed + 1000), in their own results
# folder. Settings are chosen here and fixed before the default experiment, whose sequences are
# the test set, is scored: the every-keyframe weights (docs/propagation.md#propagation-from-every-keyframe)
# were swept on this split. The same scenes as labelprop.realism.lens_blur's development scenes
# (seed offset 1000; tests/test_every_keyframe.py keeps the two in step).
#   snakemake -j2 results_dev/tables/propagation_table2.csv --config 'overrides=["experiment=dev"]'
defaults:
  - paper
  - _self_

results: results_dev
experiment:
  name: dev
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 69, keyframes: 4, seed: 1001, evaluation_frames: 4}
    - {name: hv-c5, role: train, frames: 259, keyframes: 4, seed: 1002, evaluation_frames: 4}
    - {name: studyroom, role: train, frames: 204, keyframes: 4, seed: 1003, evaluation_frames: 4}
    - {name: mit-32, role: train, frames: 151, keyframes: 4, seed: 1004, evaluation_frames: 4}
    - {name: dorm, role: test, frames: 144, keyframes: 4, seed: 1005, evaluation_frames: 4}
    - {name: hv-c6, role: test, frames: 116, keyframes: 4, seed: 1006, evaluation_frames: 4}
    - {name: hv-c8, role: test, frames: 132, keyframes: 4, seed: 1007, evaluation_frames: 4}
    - {name: mit-lab, role: test, frames: 441, keyframes: 4, seed: 1008, evaluation_frames: 4}
