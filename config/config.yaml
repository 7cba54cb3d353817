# Root of the Hydra config tree. Pick options with overrides, e.g.
#   snakemake -j2 all --config 'overrides=["experiment=smoke", "crf.potts=5.0"]'
defaults:
  - labelprop_schema
  - _self_
  - dataset: synthetic
  - classes@classes.propagation: paper1
  - classes@classes.mapping: nyu12
  - poses: gt
  - odometry: default
  - superpixels: default
  - propagation: default
  - crf: default
  - projection: default
  - projection_refined: default
  - optical_flow: default
  - segnet: cpu
  - segmentation: default
  - mapping: default
  - report: default
  - realism: reference
  - experiment: paper

results: results

# Keyframe split (paper 1, Table I): ceil(ratio * KF-all) keyframes propagate, the rest evaluate.
split:
  ratio: 0.75
  seed: 0

# Parameter sweeps (labelprop.config.experiment.SweepsConfig); experiment=sweep_potts / sweep_keyframes set them.
experiment:
  sweeps:
    potts: []
    keyframe_ratio: []
    methods: []
