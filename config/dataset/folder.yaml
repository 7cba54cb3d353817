# One's own recording in the plain folder format (labelprop.datasets.folder):
#   <root>/<sequence>/{color/, depth/, intrinsics.json|intrinsics.txt, poses.txt (optional)}
# `labelprop ingest folder SRC NAME` writes the store and an experiment that sets root.
name: folder
root: null
frame_rate: 30.0              # no timestamps in the format: frame n is at n / frame_rate s
depth_scale: 1000.0           # depth counts per metre (1000: millimetres; RealSense default; Azure Kinect too)
intrinsics: null              # [fx, fy, cx, cy]; null: intrinsics.json or intrinsics.txt in the folder
