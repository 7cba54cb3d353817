# @package _global_
# The default experiment as it was before the realistic scenes: the clean synthetic world
# (dataset=synthetic_clean: boxes, a mild depth model, pixel-perfect keyframe labels),
# ground-truth poses, and paper 1's Table I scaled in frames (Table I's / 40, keyframes / 5,
# at least 4) sampled every 2nd frame of a 30 Hz camera, so keyframes are about 4x closer in
# time than in SUN3D. Kept to compare the two worlds side by side:
#   snakemake -j2 all --config 'overrides=["experiment=paper_clean","results=results_clean"]'
defaults:
  - override /dataset: synthetic_clean
  - override /poses: gt
  - _self_

experiment:
  name: paper_clean
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 47, keyframes: 16, seed: 1}
    - {name: hv-c5, role: train, frames: 52, keyframes: 5, seed: 2}
    - {name: studyroom, role: train, frames: 83, keyframes: 10, seed: 3}
    - {name: mit-32, role: train, frames: 136, keyframes: 22, seed: 4}
    - {name: dorm, role: test, frames: 67, keyframes: 11, seed: 5}
    - {name: hv-c6, role: test, frames: 24, keyframes: 5, seed: 6}
    - {name: hv-c8, role: test, frames: 25, keyframes: 5, seed: 7}
    - {name: mit-lab, role: test, frames: 48, keyframes: 4, seed: 8}
  mapping_sequences:
    - {name: scene1, role: train, frames: 40, keyframes: 4, seed: 101}
    - {name: scene2, role: train, frames: 40, keyframes: 4, seed: 102}
    - {name: scene3, role: train, frames: 40, keyframes: 4, seed: 103}
    - {name: scene4, role: train, frames: 40, keyframes: 4, seed: 104}
# ours (projection_refined) labels every frame then; Table II's other rows score every 5th frame
# (and every evaluation keyframe), which keeps the paper's decode (2.4 s a frame) within the budget
propagation:
  frame_every: 1
  score_every: 5
