# TUM RGB-D: <root>/<sequence>/{rgb.txt,depth.txt,groundtruth.txt,rgb/,depth/}
# (sequence = the extracted folder, e.g. rgbd_dataset_freiburg1_desk). No labels.
# The default dataset.association_tolerance is TUM's associate.py's (colour/depth and pose);
# dataset.intrinsics null: the freiburg1/2/3 calibration from the sequence name. Other keys:
# the schema's defaults (docs/config.md).
name: tum
depth_scale: 5000.0           # depth counts per metre
