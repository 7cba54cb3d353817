# @package _global_
# A tiny run for tests and a quick look: two short sequences at 160x120, one mapping scene.
experiment:
  name: smoke
  propagation_sequences:
    - {name: hotel-umd, role: train, frames: 8, keyframes: 4, seed: 1}
    - {name: dorm, role: test, frames: 8, keyframes: 4, seed: 5}
  mapping_sequences:
    - {name: scene1, role: train, frames: 6, keyframes: 2, seed: 101}
dataset:
  render:
    width: 160
    height: 120
# Eight frames: ours (projection_refined) labels every one of them (Prop-large takes every 2nd).
propagation:
  frame_every: 1
  score_every: 2
# SegNet (Table III) in seconds: a two-stage network, a few iterations, both schedules of
# equal length (so each model serves both column groups); every 2nd frame so Prop-large is not
# empty; two seeds, the fewest a paired test takes.
segnet:
  network:
    widths: [8, 16]
    convs: [1, 1]
    width: 64
    height: 48
  schedule:
    iterations_small: 20
    iterations_large: 20
    equal_iterations: 20
    seeds: [0, 1]
  sets:
    prop_large_every: 2
