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
  - every_keyframe: default
  - optical_flow: default
  - evidence: default
  - segnet: cpu
  - segmentation: default
  - mapping: default
  - report: default
  - realism: reference
  - experiment: paper

# Every key's default is in the schema dataclasses (src/labelprop/config/, listed in docs/config.md):
# a file here sets only what its option changes. `results`, the keyframe split (`split`: paper 1,
# Table I) and the sweeps (`experiment.sweeps`, set by experiment=sweep_potts / sweep_keyframes)
# have no file of their own: override them, e.g. split.ratio=0.5.
