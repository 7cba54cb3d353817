# Later stages use the visual odometry of paper 2, section 3.1 (Shi-Tomasi + Lucas-Kanade,
# SIFT + FLANN, RANSAC + SVD, ICP fallback). Every knob is in the odometry group
# (labelprop.config.poses.OdometryConfig).
method: odometry
