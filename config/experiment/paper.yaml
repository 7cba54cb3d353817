# @package _global_
# Default experiment: paper 1's 8 sequences with the keyframe spacing of its Table I in seconds
# (SUN3D at 30 Hz: Table I's frames / KF-all, 0.76 s for hotel-umd to 4.9 s for mit-lab), as
# shorter contiguous stretches of 4 keyframes each (3 propagate, 1 evaluates), so the laptop
# budget is kept without compressing time. Four more annotated frames per sequence, drawn between
# the keyframes, only evaluate: Table II scores 5 frames per sequence, 40 in all. Frames are rendered at 30 Hz on the realistic
# synthetic scenes, and propagation uses poses estimated from the degraded frames (visual
# odometry), as a user gets them. Sequences 1-4 train SegNet, 5-8 test it.
# Paper 2's four scenes (NYU classes) are the mapping sequences: 150 frames (5 s) of video each,
# mapped at keyframes chosen by motion on the estimated trajectory (mapping.frames), as paper 2
# runs; experiment=mapping_consecutive keeps the consecutive-frame regime.
defaults:
  - override /poses: odometry
  - _self_

experiment:
  name: paper
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 69, keyframes: 4, seed: 1, evaluation_frames: 4}
    - {name: hv-c5, role: train, frames: 259, keyframes: 4, seed: 2, evaluation_frames: 4}
    - {name: studyroom, role: train, frames: 204, keyframes: 4, seed: 3, evaluation_frames: 4}
    - {name: mit-32, role: train, frames: 151, keyframes: 4, seed: 4, evaluation_frames: 4}
    - {name: dorm, role: test, frames: 144, keyframes: 4, seed: 5, evaluation_frames: 4}
    - {name: hv-c6, role: test, frames: 116, keyframes: 4, seed: 6, evaluation_frames: 4}
    - {name: hv-c8, role: test, frames: 132, keyframes: 4, seed: 7, evaluation_frames: 4}
    - {name: mit-lab, role: test, frames: 441, keyframes: 4, seed: 8, evaluation_frames: 4}
  mapping_sequences:
    - {name: scene1, role: train, frames: 150, keyframes: 4, seed: 101}
    - {name: scene2, role: train, frames: 150, keyframes: 4, seed: 102}
    - {name: scene3, role: train, frames: 150, keyframes: 4, seed: 103}
    - {name: scene4, role: train, frames: 150, keyframes: 4, seed: 104}
  # Six more rooms that only train the segment classifier (Table 2 leaves one of ten rooms out):
  # 40 frames each, every mapping.classifier.train_frame_stride-th used, never mapped.
  classifier_rooms:
    - {name: room5, role: train, frames: 40, keyframes: 2, seed: 105}
    - {name: room6, role: train, frames: 40, keyframes: 2, seed: 106}
    - {name: room7, role: train, frames: 40, keyframes: 2, seed: 107}
    - {name: room8, role: train, frames: 40, keyframes: 2, seed: 108}
    - {name: room9, role: train, frames: 40, keyframes: 2, seed: 109}
    - {name: room10, role: train, frames: 40, keyframes: 2, seed: 110}
