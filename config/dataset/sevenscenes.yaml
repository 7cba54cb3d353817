# Microsoft 7-Scenes: <root>/<sequence>/frame-NNNNNN.{color.png|jpg,depth.png,pose.txt}
# (e.g. root=/data/7scenes, sequence redkitchen). No labels: stores have no keyframes.
# No timestamps in the format: frame n is at n / dataset.frame_rate s. dataset.intrinsics null:
# camera-intrinsics.txt if present, else fx=fy=585, cx=320, cy=240. Other keys: the schema's
# defaults (docs/config.md).
name: sevenscenes
