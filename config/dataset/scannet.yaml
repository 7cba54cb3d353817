# ScanNet scans (labelprop.datasets.scannet): <root>/<sequence>/<sequence>.sens, e.g.
# root=/data/scannet/scans, sequence scene0000_00 (or <root>/<sequence> the .sens file itself).
# Colour is resized onto the 640x480 depth grid; the store has the depth camera's intrinsics and
# the file's camera-to-world poses. Depth is the file's depth shift counts per metre unless
# dataset.depth_scale is set. No labels here: stores have no keyframes. Other keys: the schema's
# defaults (docs/config.md).
name: scannet
