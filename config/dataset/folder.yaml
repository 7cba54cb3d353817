# One's own recording in the plain folder format (labelprop.datasets.folder):
#   <root>/<sequence>/{color/, depth/, intrinsics.json|intrinsics.txt, poses.txt (optional)}
# `labelprop ingest folder SRC NAME` writes the store and an experiment that sets root.
# No timestamps in the format: frame n is at n / dataset.frame_rate s. dataset.intrinsics null:
# intrinsics.json or intrinsics.txt in the folder. Other keys: the schema's defaults (docs/config.md).
name: folder
depth_scale: 1000.0           # depth counts per metre (1000: millimetres; RealSense default; Azure Kinect too)
