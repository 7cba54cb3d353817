# Built-in procedural indoor scenes rendered with Open3D ray casting (no download needed).
# Every sequence of the experiment is a room built from (seed, sequence seed). The sensor,
# camera and annotation effects below are calibrated against real Kinect frames (7-Scenes
# redkitchen, config/realism/reference.yaml; results/tables/sensor_realism.md compares them).
# dataset=synthetic_clean is the clean world of earlier versions.
# Renderer (labelprop.datasets.synthetic.SyntheticSettings; an unknown key is an error).
render:
  width: 640
  height: 480
  fx: 525.0            # intrinsics at 640x480, scaled with width/height
  fy: 525.0
  cx: 319.5
  cy: 239.5
  frame_step: 0.0333333333   # trajectory seconds between rendered frames: a 30 Hz camera
  depth_min: 0.4       # metres; nearer reads 0
  depth_max: 4.5       # metres; farther reads 0
  grazing_deg: 75.0    # steeper viewing angles read 0
  depth_noise: true    # Kinect axial noise 0.0012 + 0.0019 (z - 0.4)^2 m, times depth_noise_scale
  edge_dropout: 0.2    # chance a pixel behind a depth edge reads 0 (besides the projector shadow)
  color_noise: 3.0     # colour noise std in intensity levels
  exposure_drift: 0.15 # amplitude of the slow gain drift
  threads: 1           # Open3D ray-casting threads (results do not depend on it)
  room_types: [bedroom, living_room, office]  # drawn per sequence (labelprop.datasets.synthetic.rooms; boxes = the clean world's)
  glance_up_deg: 40.0  # the person now and then glances up at the ceiling
  walk_pace: 2.4       # speed-ups of the hand-held path's walking and looking around,
  look_pace: 0.9       # matched to the real recording's motion per frame
  no_depth_materials: [window, screen]  # texture kinds that return no depth (glass cabinet doors show what is behind)
  dark_dropout: 0.8    # chance a black surface returns no depth
  dark_albedo: 0.3     # albedo luminance above which surfaces always return depth
  specular_materials: [metal]  # glossy texture kinds that drop out when seen head-on
  specular_deg: 12.0
  depth_noise_scale: 0.5
  depth_noise_correlation_px: 4.0  # structured light: errors agree over a few pixels
  depth_quantisation: true         # Kinect v1 1/8-pixel disparity steps
  projector_shadow: true           # no depth where the projector (7.5 cm to the right) is blocked
  depth_invalid_columns: 8         # Kinect v1: the right-most columns never have depth
  depth_registration_px: [8.0, 2.0]  # unregistered depth: parallax of the 2.5 cm IR-colour baseline at 1.8 m
  depth_time_offset_s: 0.016       # depth captured this long after colour
  lens_blur_px: 0.8                # soft optics of a consumer colour camera (chosen on development scenes: docs/realistic_scenes.md)
  motion_blur_s: 0.015             # exposure time: blur along the camera's motion
  white_balance_drift: 0.05        # amplitude of each channel's slow gain drift
  jpeg_quality: 85                 # colour JPEG-compressed as recordings are (0 = lossless)
# Keyframe annotations as a LabelMe annotator makes them (labelprop.datasets.annotation).
annotation:
  style: polygons      # exact | polygons
  boundary_px: 2       # unlabelled pixels either side of class borders
  skip_small: 0.3      # chance a small object (dataset.annotation.small_object_px) is left out
