# How the estimated trajectories (poses/odometry, poses/rgbd_odometry) are computed; poses.method
# picks which one later stages read. Every key: labelprop.config.poses.OdometryConfig.
# Override any of them, e.g.
#   poses=odometry odometry.features.descriptor=orb odometry.icp.method=colored
anchor: gt_first
min_depth_m: 0.3
max_depth_m: 4.0
min_valid_depth: 0.1
identical_threshold: 0.05
max_translation_m: 0.3
max_rotation_deg: 30.0
keyframe_min_inliers: 150
keyframe_max_gap: 30
features:
  max_corners: 400
  corner_quality: 0.01
  corner_min_distance: 10
  lk_window: 21
  lk_levels: 3
  lk_max_error_px: 1.0
  descriptor: sift
  max_keypoints: 600
  descriptor_scale: 0.5
  ratio: 0.8
  flann_checks: 32
  keypoints: fallback
ransac:
  iterations: 300
  threshold_m: 0.02
  min_inliers: 25
  min_inlier_ratio: 0.2
  refine_rounds: 3
  seed: 0
icp:
  method: point_to_plane
  scale: 0.25
  max_distance_m: 0.05
  iterations: 10
  min_fitness: 0.3
  refine: false
rgbd:
  max_depth_diff_m: 0.07
  scale: 0.5
