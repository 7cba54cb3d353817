# Later stages use Open3D's dense RGB-D odometry (hybrid photometric + depth term), chained;
# its knobs are odometry.rgbd.* and the odometry group's depth range.
method: rgbd_odometry
