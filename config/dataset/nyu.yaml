# NYU Depth v2 raw: <root>/<scene>/{d-*.pgm,r-*.ppm,a-*.dump} (e.g. root=/data/nyu_raw,
# scene bedroom_0001). Keyframes come from the labelled file when nyu_labeled_mat is set.
name: nyu
root: null
association_tolerance: 0.05   # seconds between a depth frame and its nearest colour frame
max_unpaired: 0.05
unknown_names: warn           # most of the 894 NYU names are outside a 12/13/40-class set: warn lists them
nyu_labeled_mat: null         # e.g. /data/nyu_depth_v2_labeled.mat
nyu_register_depth: true
download_url: http://horatio.cs.nyu.edu/mit/silberman/nyu_depth_v2/
download_timeout_s: 20.0
