# Later stages use the frame store's ground-truth trajectory; tables/poses.* still compares
# the estimated trajectories (table_methods) against it. Estimation knobs: see odometry.yaml.
defaults:
  - estimation
  - _self_

method: gt
