# SUN3D: <root>/<sequence>/{intrinsics.txt,image/,depth/,extrinsics/,annotation/index.json}
# A sequence name 'place__scan' also finds the mirror layout <root>/place/scan.
# The annotated frames of annotation/index.json are the keyframes. Other keys: the schema's
# defaults (docs/config.md).
name: sun3d
association_tolerance: 0.05   # seconds between an image and its nearest depth frame
download_url: http://sun3d.cs.princeton.edu/data/
