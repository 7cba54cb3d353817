# NYU Depth v2 raw: <root>/<scene>/{d-*.pgm,r-*.ppm,a-*.dump} (e.g. root=/data/nyu_raw,
# scene bedroom_0001). Keyframes come from the labelled file when nyu_labeled_mat is set
# (e.g. /data/nyu_depth_v2_labeled.mat). Most of the 894 NYU names are outside a 12/13/40-class
# set: unknown_names=warn (the default) lists them. Other keys: the schema's defaults (docs/config.md).
name: nyu
association_tolerance: 0.05   # seconds between a depth frame and its nearest colour frame
download_url: http://horatio.cs.nyu.edu/mit/silberman/nyu_depth_v2/
