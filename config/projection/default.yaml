# Label propagation by projection (paper 1, III-B): keyframe points -> frame k, with a z-buffer
# and depth-consistency occlusion test. Every key and its default:
# labelprop.config.propagation.ProjectionConfig (docs/config.md); this option changes none of them.
