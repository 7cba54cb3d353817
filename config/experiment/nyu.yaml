# @package _global_
# NYU Depth v2 raw scenes as paper 2's mapping scenes (paper 2 does not name its four scenes;
# these are examples of the raw-scene folder names). Set dataset.nyu_labeled_mat for keyframes.
experiment:
  name: nyu
  mapping_sequences:
    - {name: bedroom_0001, role: train, frames: 300}
    - {name: kitchen_0003, role: train, frames: 300}
