# Built-in procedural indoor scenes rendered with Open3D ray casting (no download needed).
name: synthetic
root: null
seed: 0
# Renderer settings (labelprop.datasets.synthetic.SyntheticSettings); unset keys keep their defaults.
render:
  width: 640
  height: 480
annotation_boundary_px: 0
