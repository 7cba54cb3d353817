# How the estimated trajectories (poses/odometry, poses/rgbd_odometry) are computed; poses.method
# picks which one later stages read. Every key and its default: labelprop.config.poses.OdometryConfig
# (docs/config.md); this option changes none of them. Override any of them, e.g.
#   poses=odometry odometry.features.descriptor=orb odometry.icp.method=colored
