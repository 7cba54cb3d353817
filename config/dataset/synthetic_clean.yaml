# The clean synthetic world of earlier versions: axis-aligned boxes, a mild depth model,
# exact poses and pixel-perfect keyframe labels. Kept to compare with the realistic default
# (dataset=synthetic): `snakemake -j2 all --config 'overrides=["dataset=synthetic_clean"]'`.
# Its annotation is the schema's default (exact labels, no unlabelled border). Every render
# effect is off, as in SyntheticSettings' defaults; the render keys are spelled out to be read
# (dataset.render is a free dict the render jobs receive whole, so it lists what they get).
render:
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  cx: 319.5
  cy: 239.5
  frame_step: 0.0666666667   # every 2nd frame of a 30 Hz camera
  depth_min: 0.4
  depth_max: 4.5
  grazing_deg: 75.0
  depth_noise: true          # axial noise only, independent per pixel
  edge_dropout: 0.5
  color_noise: 2.0
  exposure_drift: 0.15
  threads: 1
  room_types: [boxes]
