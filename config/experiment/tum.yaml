# @package _global_
# A TUM RGB-D sequence with motion-capture poses (no labels, so no keyframes).
experiment:
  name: tum
  propagation_sequences:
    - {name: rgbd_dataset_freiburg1_desk, role: train, frames: 100}
