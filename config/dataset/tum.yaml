# TUM RGB-D: <root>/<sequence>/{rgb.txt,depth.txt,groundtruth.txt,rgb/,depth/}
# (sequence = the extracted folder, e.g. rgbd_dataset_freiburg1_desk). No labels.
name: tum
root: null
association_tolerance: 0.02   # seconds, as TUM's associate.py (colour/depth and pose)
max_unpaired: 0.05
depth_scale: 5000.0           # depth counts per metre
intrinsics: null              # null: freiburg1/2/3 calibration from the sequence name
