# Microsoft 7-Scenes: <root>/<sequence>/frame-NNNNNN.{color.png|jpg,depth.png,pose.txt}
# (e.g. root=/data/7scenes, sequence redkitchen). No labels: stores have no keyframes.
name: sevenscenes
root: null
frame_rate: 30.0              # no timestamps in the format: frame n is at n / frame_rate s
intrinsics: null              # null: camera-intrinsics.txt if present, else fx=fy=585, cx=320, cy=240
