# projection_every_keyframe (beyond both papers): which keyframes besides the two nearest a frame
# reads, and how much each counts. Every key and its default:
# labelprop.config.propagation.EveryKeyframeConfig (docs/config.md); this option changes none of them.
