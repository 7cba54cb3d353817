# Built-in procedural indoor scenes rendered with Open3D ray casting (no download needed).
# Every sequence of the experiment is a room built from (seed, sequence seed).
name: synthetic
root: null
seed: 0
# Renderer (labelprop.datasets.synthetic.SyntheticSettings; an unknown key is an error).
render:
  width: 640
  height: 480
  fx: 525.0            # intrinsics at 640x480, scaled with width/height
  fy: 525.0
  cx: 319.5
  cy: 239.5
  frame_step: 0.0666666667   # trajectory seconds between rendered frames (every 2nd frame of 30 Hz)
  depth_min: 0.4       # metres; nearer reads 0
  depth_max: 4.5       # metres; farther reads 0
  grazing_deg: 75.0    # steeper viewing angles read 0
  depth_noise: true    # Kinect axial noise 0.0012 + 0.0019 (z - 0.4)^2 m
  edge_dropout: 0.5    # chance a pixel behind a depth edge reads 0
  color_noise: 2.0     # colour noise std in intensity levels
  exposure_drift: 0.15 # amplitude of the slow gain drift
  threads: 1           # Open3D ray-casting threads (results do not depend on it)
# Keyframe annotations: pixels this close to a class border stay unlabelled (as polygons leave them).
annotation_boundary_px: 0
