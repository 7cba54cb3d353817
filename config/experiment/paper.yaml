# @package _global_
# Default experiment: paper 1's 8 sequences with the structure of its Table I, scaled down so
# the whole pipeline runs on a laptop. Frames are Table I's / 40 and keyframes Table I's / 5
# (at least 4), so keyframe spacing keeps each sequence's relative spacing; the renderer samples
# the hand-held trajectory every few sensor frames. Sequences 1-4 train SegNet, 5-8 test it.
# Paper 2's four scenes (NYU classes) are the mapping sequences.
experiment:
  name: paper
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
