# @package _global_
# Paper 1's Table I exactly: frame and keyframe counts of the 8 SUN3D sequences (hours of CPU).
experiment:
  name: paper_full
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 1869, keyframes: 82, seed: 1}
    - {name: hv-c5, role: train, frames: 2063, keyframes: 24, seed: 2}
    - {name: studyroom, role: train, frames: 3322, keyframes: 49, seed: 3}
    - {name: mit-32, role: train, frames: 5444, keyframes: 109, seed: 4}
    - {name: dorm, role: test, frames: 2675, keyframes: 56, seed: 5}
    - {name: hv-c6, role: test, frames: 961, keyframes: 25, seed: 6}
    - {name: hv-c8, role: test, frames: 1003, keyframes: 23, seed: 7}
    - {name: mit-lab, role: test, frames: 1906, keyframes: 13, seed: 8}
  mapping_sequences:
    - {name: scene1, role: train, frames: 300, keyframes: 10, seed: 101}
    - {name: scene2, role: train, frames: 300, keyframes: 10, seed: 102}
    - {name: scene3, role: train, frames: 300, keyframes: 10, seed: 103}
    - {name: scene4, role: train, frames: 300, keyframes: 10, seed: 104}
dataset:
  render:
    frame_step: 0.0333333333
