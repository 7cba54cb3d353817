# Semantic mapping (paper 2, sections 3.4, 4, 5.3): segment features + probabilistic SVM,
# semantic transfer, voxel fusion, majority vote (baseline) and dense CRF (ours).
frames:
  selection: motion
  min_translation_m: 0.10
  min_rotation_deg: 10.0
  gravity: estimate
  gravity_frame_stride: 2
  gravity_normal_step: 10
voxel_size: 0.05
pixel_stride: 2
features:
  min_depth_m: 0.1
  max_depth_m: 10.0
  normal_step: 3
  floor_height: 0.0
  floor_percentile: 1.0
classifier:
  # nyu_labelled (paper 2's protocol) needs the real labelled set: set the two paths below
  protocol: leave_one_scene_out
  nyu_labelled_mat: null
  nyu_splits_mat: null
  nyu_image_stride: 1
  train_frame_stride: 2
  max_train_segments: 4000
  kernel: rbf
  C: 10.0
  gamma: scale
  class_weight: null
  calibration_folds: 3
  seed: 0
transfer:
  c: 0.5
crf:
  iterations: 5
  appearance_weight: 5.0
  appearance_theta_m: 0.2
  appearance_theta_color: 20.0
  smoothness_weight: 3.0
  smoothness_theta_m: 0.08
  probability_floor: 1.0e-4
figure:
  width: 480
  height: 360
  back_off_m: 1.0
  raise_m: 0.5
