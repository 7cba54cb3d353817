# Label propagation by projection (paper 1, III-B): keyframe points -> frame k, with a z-buffer
# and depth-consistency occlusion test. Every key: labelprop.config.propagation.ProjectionConfig.
occlusion: depth
depth_tolerance_m: 0.05
depth_tolerance_rel: 0.03
accept_missing_depth: true
