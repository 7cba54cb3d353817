# SUN3D: <root>/<sequence>/{intrinsics.txt,image/,depth/,extrinsics/,annotation/index.json}
# A sequence name 'place__scan' also finds the mirror layout <root>/place/scan.
# The annotated frames of annotation/index.json are the keyframes.
name: sun3d
root: null
association_tolerance: 0.05   # seconds between an image and its nearest depth frame
max_unpaired: 0.05
unknown_names: warn           # warn | error when an annotation names an object outside the class set
polygon_margin_px: 2.0
download_url: http://sun3d.cs.princeton.edu/data/
download_timeout_s: 20.0
