# Real-sensor reference of the synthetic frames (labelprop.realism.statistics, docs/realism.md).
# Written by the command in source.command; the workflow's results/tables/sensor_realism.md
# compares every synthetic sequence with these numbers (a synthetic statistic matches within
# realism.tolerance, relative: |synthetic / real - 1| <= tolerance).
reference:
  depth_missing_fraction: 0.109104  # fraction of pixels without depth (depth 0)
  depth_noise_std_mm_at_2m: 4.09051  # median residual std (mm) of 7x7 plane fits on depth 1.5-2.5 m
  depth_color_edge_offset_px: 7  # median distance (px) from a depth edge to the nearest colour edge
  translation_per_frame_mm: 7.39285  # median camera translation between consecutive frames (mm)
  rotation_per_frame_deg: 0.447353  # median camera rotation between consecutive frames (degrees)
  color_sharpness: 143.421  # variance of the Laplacian of grey (mean over frames)
  seconds_between_keyframes: 2.09552  # mean time between annotated keyframes of the keyframe grid (s)
source:
  dataset: "Microsoft 7-Scenes redkitchen (hand-held Kinect v1, 640x480, 30 Hz), frames 000000-000999 as redistributed in andyzeng/tsdf-fusion-python"
  frames: "200 of 1000 frames sampled evenly for the image statistics; all 1000 poses for the motion"
  date: "2026-12-15"
  command: "python -m labelprop.realism /work/shared/data/7scenes-redkitchen/data --frames 200 --reference config/realism/reference.yaml --dataset 'Microsoft 7-Scenes redkitchen (hand-held Kinect v1, 640x480, 30 Hz), frames 000000-000999 as redistributed in andyzeng/tsdf-fusion-python'"
  keyframes: "not in the recording (it has no annotations): paper 1 Table I (SUN3D), mean over its 8 sequences of frames / KF-all / 30 Hz (hotel-umd 1869/82, hv-c5 2063/24, studyroom 3322/49, mit-32 5444/109, dorm 2675/56, hv-c6 961/25, hv-c8 1003/23, mit-lab 1906/13)"
# Why a statistic may stay outside tolerance; printed under the table when it does.
known_gaps:
  depth_color_edge_offset_px: "the procedural textures (wood grain, fabric, checker floors) give Canny far more colour edges than the real kitchen, so the colour edge nearest to a displaced depth edge is often a texture edge; the depth image is shifted by 8 px, the parallax of the Kinect's 2.5 cm IR-to-colour baseline at 1.8 m, and 11 px still read only 4.3 px."
  color_sharpness: "dataset.render.lens_blur_px is chosen on development scenes (other seeds of the same eight recipes; docs/realistic_scenes.md has their table), never on these: the mean over frames of the Laplacian's variance moves more between two draws of the recipes at one blur than the tolerance allows, so the reported scenes can land outside it."
