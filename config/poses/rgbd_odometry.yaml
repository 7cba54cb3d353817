# Later stages use Open3D's dense RGB-D odometry (hybrid photometric + depth term), chained;
# its knobs are odometry.rgbd.* plus the group's chaining keys (depth range, anchor,
# min_valid_depth, identical_threshold, max_translation_m, max_rotation_deg).
method: rgbd_odometry
