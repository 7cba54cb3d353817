# Later stages use the frame store's ground-truth trajectory; tables/poses.* still compares
# the estimated trajectories (poses.table_methods) against it. Estimation knobs: the odometry
# group (config/odometry/default.yaml); the table's keys and defaults: labelprop.config.poses.PosesConfig.
method: gt
