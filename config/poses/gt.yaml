# Later stages use the frame store's ground-truth trajectory (poses.method's default, gt);
# tables/poses.* still compares the estimated trajectories (poses.table_methods) against it.
# Estimation knobs: the odometry group (labelprop.config.poses.OdometryConfig); the table's keys
# and defaults: labelprop.config.poses.PosesConfig (docs/config.md). This option changes none of them.
